// libFuzzer target: arbitrary text as a route file: the TOML reader, its checks, the projection
// to local metres and the description the firmware would receive. Only RouteError may come out
// (a clear message naming the file and key); anything else, or a crash, is a failure.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "airtube/route/flight_plan.hpp"
#include "airtube/route/local_route.hpp"
#include "airtube/route/route_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const airtube::route::RouteSpec spec = airtube::route::parseRoute(text, "fuzz.toml");
    const airtube::route::LocalRoute local = airtube::route::projectRoute(spec);
    const airtube::route::RouteDescription d =
        airtube::route::makeRouteDescription(local, "fuzz.toml");
    if (d.num_stops < 2 || d.num_stops > airtube::route::kMaxStops) std::abort();
  } catch (const airtube::route::RouteError& e) {
    if (std::string(e.what()).find("fuzz.toml") == std::string::npos) std::abort();
  }
  return 0;
}
