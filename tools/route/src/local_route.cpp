#include "airtube/route/local_route.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <algorithm>

namespace airtube::route {
namespace {

const GeographicLib::TransverseMercator& projection() {
  static const GeographicLib::TransverseMercator tm(GeographicLib::Constants::WGS84_a(),
                                                    GeographicLib::Constants::WGS84_f(), 1.0);
  return tm;
}

}  // namespace

LocalRoute projectRoute(const RouteSpec& spec) {
  LocalRoute route;
  route.spec = spec;
  double lon_min = spec.stops.front().lon_deg, lon_max = lon_min;
  for (const auto& s : spec.stops) {
    lon_min = std::min(lon_min, s.lon_deg);
    lon_max = std::max(lon_max, s.lon_deg);
    for (const auto& v : s.via) {
      lon_min = std::min(lon_min, v.lon_deg);
      lon_max = std::max(lon_max, v.lon_deg);
    }
  }
  route.central_meridian_deg = 0.5 * (lon_min + lon_max);
  route.origin_lat_deg = spec.stops.front().lat_deg;
  route.origin_lon_deg = spec.stops.front().lon_deg;
  double x0 = 0, y0 = 0;
  projection().Forward(route.central_meridian_deg, route.origin_lat_deg, route.origin_lon_deg, x0,
                       y0);
  auto project = [&](double lat, double lon, double& x, double& y) {
    projection().Forward(route.central_meridian_deg, lat, lon, x, y);
    x -= x0;
    y -= y0;
  };
  for (const auto& s : spec.stops) {
    LocalStop ls;
    ls.name = s.name;
    ls.ground_alt_m = s.ground_alt_m;
    project(s.lat_deg, s.lon_deg, ls.x_m, ls.y_m);
    for (const auto& v : s.via) {
      LocalPoint p;
      project(v.lat_deg, v.lon_deg, p.x_m, p.y_m);
      p.alt_m = v.alt_m.value_or(spec.cruise_altitude_m);
      ls.via.push_back(p);
    }
    route.stops.push_back(std::move(ls));
  }
  return route;
}

void localToGeodetic(const LocalRoute& route, double x_m, double y_m, double& lat_deg,
                     double& lon_deg) {
  double x0 = 0, y0 = 0;
  projection().Forward(route.central_meridian_deg, route.origin_lat_deg, route.origin_lon_deg, x0,
                       y0);
  projection().Reverse(route.central_meridian_deg, x_m + x0, y_m + y0, lat_deg, lon_deg);
}

}  // namespace airtube::route
