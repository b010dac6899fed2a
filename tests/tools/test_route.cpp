// Route files: the bay-area route, the projection against geodesics, and every bad-input error.
#include <GeographicLib/Geodesic.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/route/local_route.hpp"
#include "airtube/route/route_spec.hpp"

using namespace airtube::route;

namespace {
const std::string kRoutes = std::string(AIRTUBE_SOURCE_DIR) + "/tools/routes/";

const char* kGoodStops = R"(
[[stop]]
name = "A"
lat_deg = 37.0
lon_deg = -122.0
[[stop]]
name = "B"
lat_deg = 37.1
lon_deg = -122.0
)";

std::string errorOf(const std::string& text) {
  try {
    static_cast<void>(parseRoute(text, "test.toml"));  // only its error is wanted
  } catch (const RouteError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("the bay-area route reads with the paper's stops and defaults", "[route]") {
  const RouteSpec spec = readRouteFile(kRoutes + "bay_area.toml");
  CHECK(spec.name == "bay_area");
  REQUIRE(spec.stops.size() == 3);
  CHECK(spec.stops[1].name.find("Ferry Building") != std::string::npos);
  CHECK(spec.cruise_altitude_m == 100);
  CHECK(spec.cruise_speed_mps == 50);
  CHECK(spec.tube_radius_m == 50);
  CHECK(spec.dwell_s == 30);
}

TEST_CASE("projection: leg lengths equal the geodesic distances", "[route]") {
  const RouteSpec spec = readRouteFile(kRoutes + "bay_area.toml");
  const LocalRoute local = projectRoute(spec);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  CHECK(local.stops[0].x_m == Approx(0.0).margin(1e-6));
  CHECK(local.stops[0].y_m == Approx(0.0).margin(1e-6));
  double total_km = 0;
  for (std::size_t i = 1; i < spec.stops.size(); ++i) {
    double s12 = 0;
    geod.Inverse(spec.stops[i - 1].lat_deg, spec.stops[i - 1].lon_deg, spec.stops[i].lat_deg,
                 spec.stops[i].lon_deg, s12);
    const double dx = local.stops[i].x_m - local.stops[i - 1].x_m;
    const double dy = local.stops[i].y_m - local.stops[i - 1].y_m;
    const double planar = std::hypot(dx, dy);
    // Scale error of transverse Mercator within 15 km of its central meridian: < 1e-5.
    CHECK(planar == Approx(s12).epsilon(1e-5));
    total_km += s12 / 1000;
  }
  CHECK(total_km == Approx(58.6).margin(0.1));  // FACTS.md: 14.6 + 44.0 km
  // San Francisco is west and south of Berkeley; Palo Alto further south and east.
  CHECK(local.stops[1].x_m < -10000);
  CHECK(local.stops[1].y_m < 0);
  CHECK(local.stops[2].y_m < -45000);
  // Round trip back to geodetic.
  double lat = 0, lon = 0;
  localToGeodetic(local, local.stops[2].x_m, local.stops[2].y_m, lat, lon);
  CHECK(lat == Approx(37.4434).margin(1e-9));
  CHECK(lon == Approx(-122.1651).margin(1e-9));
}

TEST_CASE("via points and optional keys", "[route]") {
  const RouteSpec spec = readRouteFile(kRoutes + "short_test.toml");
  REQUIRE(spec.stops.size() == 2);
  REQUIRE(spec.stops[1].via.size() == 1);
  CHECK(*spec.stops[1].via[0].alt_m == 120);
  const LocalRoute local = projectRoute(spec);
  CHECK(local.stops[1].via[0].y_m == Approx(1000).margin(10));
  CHECK(local.stops[1].via[0].alt_m == 120);
  const RouteSpec defaults = parseRoute(std::string("name = \"d\"\n") + kGoodStops, "d.toml");
  CHECK(defaults.max_accel_mps2 == 2.0);
  CHECK(defaults.stops[0].ground_alt_m == 0.0);
}

TEST_CASE("bad route files name the file, line, key and problem", "[route]") {
  CHECK_THAT(errorOf(kGoodStops), Catch::Contains("test.toml") && Catch::Contains("'name'") &&
                                      Catch::Contains("missing"));
  CHECK_THAT(errorOf("name = \"x\"\n"), Catch::Contains("at least two stops"));
  CHECK_THAT(errorOf("name = \"x\"\n[[stop]]\nname = \"A\"\nlat_deg = 1\nlon_deg = 2\n"),
             Catch::Contains("at least two stops, found 1"));
  CHECK_THAT(errorOf("name = \"x\"\ncruise_speed_mps = -5\n" + std::string(kGoodStops)),
             Catch::Contains("test.toml:2") && Catch::Contains("cruise_speed_mps") &&
                 Catch::Contains("positive"));
  CHECK_THAT(errorOf("name = \"x\"\ntube_radius_m = 0\n" + std::string(kGoodStops)),
             Catch::Contains("tube_radius_m"));
  CHECK_THAT(errorOf("name = \"x\"\ntube_radius_m = \"wide\"\n" + std::string(kGoodStops)),
             Catch::Contains("must be a number"));
  CHECK_THAT(errorOf("name = \"x\"\ncruise_speed = 5\n" + std::string(kGoodStops)),
             Catch::Contains("unknown key") && Catch::Contains("cruise_speed"));
  std::string bad_lat = std::string("name = \"x\"\n") + kGoodStops;
  bad_lat.replace(bad_lat.find("37.1"), 4, "97.1");
  CHECK_THAT(errorOf(bad_lat), Catch::Contains("stop[1].lat_deg") && Catch::Contains("97.1") &&
                                   Catch::Contains("test.toml:9"));
  std::string dup = std::string("name = \"x\"\n") + kGoodStops;
  dup.replace(dup.find("37.1"), 4, "37.0");
  CHECK_THAT(errorOf(dup), Catch::Contains("same place"));
  CHECK_THAT(errorOf("name = \"x\"\n[[stop]\n"), Catch::Contains("TOML syntax"));
  // Found by fuzzing (tools/fuzz, route_toml): a table header whose key starts with '.' breaks
  // an internal check of toml++ 3.3.0 (undefined behaviour in a release build), and code points
  // near U+FEFF reach an unreachable branch of its Unicode tables. Both are clear errors here.
  CHECK_THAT(errorOf("name = \"x\"\n[[.4434\nlon_deg = 1\n"),
             Catch::Contains("test.toml:2: column 3") && Catch::Contains("TOML syntax"));
  CHECK_THAT(errorOf("name = \"x\"\nlon_d= -122.3\xef\xbb\xb6"
                     "4\n"),
             Catch::Contains("test.toml:2: column 14: byte 0xef") && Catch::Contains("ASCII"));
  CHECK_THAT(errorOf("name = \"x\"\n[ stop .  .x]\n"),
             Catch::Contains("test.toml:2: column 11") && Catch::Contains("cannot start with '.'"));
  CHECK_THAT(errorOf("name = \"x\"\n[[\nstop]]\n"), Catch::Contains("on the same line"));
  CHECK_THAT(errorOf("name = \"x\"\n[stop.]\n"), Catch::Contains("cannot start with ']'"));
  CHECK_THAT(errorOf("T=3725-0" + std::string(120, '_') + "4-07 8:1\n"),
             Catch::Contains("test.toml:1: column 67") && Catch::Contains("longer than 64"));
  CHECK_THAT(errorOf("name = \"\"\"x\n\"\"\"\n"), Catch::Contains("multi-line strings"));
  // A long name inside quotes is fine for this check (the name's own limit is checked later).
  CHECK_THAT(errorOf("name = \"" + std::string(80, 'n') + "\"\n"),
             !Catch::Contains("longer than 64"));
  CHECK_THAT(errorOf(std::string("name = \"x\"\n") + kGoodStops +
                     "via = [ { lat_deg = 37.05, lon = -122.0 } ]\n"),
             Catch::Contains("stop[1].via[0].lon") && Catch::Contains("unknown key"));
  CHECK_THROWS_WITH(readRouteFile("/nonexistent/route.toml"),
                    Catch::Contains("/nonexistent/route.toml") && Catch::Contains("cannot open"));
}
