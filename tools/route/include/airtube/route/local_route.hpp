#pragma once
/// @file
/// A route projected to local metres: transverse Mercator (GeographicLib, WGS84, scale 1 on a
/// central meridian through the middle of the route), x east and y north from the first stop,
/// heights above ground. A map projection keeps a 100 m cruise at 100 m: in a tangent plane at
/// Berkeley, Palo Alto would lie 184 m below the plane because of the earth's curvature.

#include <string>
#include <vector>

#include "airtube/route/route_spec.hpp"

namespace airtube::route {

struct LocalPoint {
  double x_m = 0, y_m = 0;
  double alt_m = 0;  ///< above ground
};

struct LocalStop {
  std::string name;
  double x_m = 0, y_m = 0;
  double ground_alt_m = 0;
  std::vector<LocalPoint> via;  ///< flown through on the way to this stop
};

struct LocalRoute {
  RouteSpec spec;
  double central_meridian_deg = 0;
  double origin_lat_deg = 0, origin_lon_deg = 0;
  std::vector<LocalStop> stops;
};

/// Projects a checked route.
LocalRoute projectRoute(const RouteSpec& spec);

/// Back to latitude and longitude (for maps and checks).
void localToGeodetic(const LocalRoute& route, double x_m, double y_m, double& lat_deg,
                     double& lon_deg);

}  // namespace airtube::route
