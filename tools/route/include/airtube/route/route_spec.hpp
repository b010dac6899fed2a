#pragma once
/// @file
/// A route as written in its TOML file (geodetic), and its reader.
///
/// File format (all keys documented in docs/reference/route-files.md):
///   name = "bay_area"              required
///   cruise_altitude_m = 100        above ground, default 100
///   cruise_speed_mps = 50          default 50
///   tube_radius_m = 50             default 50
///   dwell_s = 30                   at each intermediate stop, default 30
///   max_accel_mps2 = 2.0           optional (default 2.0)
///   max_climb_mps = 5.0            optional (default 5.0)
///   forecast_wind_east_mps = 0     optional: the forecast mean wind the speed plan is made for
///   forecast_wind_north_mps = 0    optional (both default 0; |w| <= 60 m/s)
///   [[stop]]                       two or more, in flight order
///   name = "Berkeley"
///   lat_deg = 37.8730
///   lon_deg = -122.2595
///   ground_alt_m = 0               optional, default 0
///   via = [ { lat_deg = .., lon_deg = .., alt_m = .. } ]   optional, flown on the way *to* this
///                                                         stop; alt_m above ground, default cruise

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace airtube::route {

/// A bad route file: the message names the file, the line where known, the key and the problem.
class RouteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ViaPoint {
  double lat_deg = 0, lon_deg = 0;
  std::optional<double> alt_m;  ///< above ground; unset: the cruise altitude
};

struct Stop {
  std::string name;
  double lat_deg = 0, lon_deg = 0;
  double ground_alt_m = 0;
  std::vector<ViaPoint> via;  ///< on the way to this stop
};

struct RouteSpec {
  std::string name;
  double cruise_altitude_m = 100;
  double cruise_speed_mps = 50;
  double tube_radius_m = 50;
  double dwell_s = 30;
  double max_accel_mps2 = 2.0;
  double max_climb_mps = 5.0;
  double forecast_wind_east_mps = 0, forecast_wind_north_mps = 0;
  std::vector<Stop> stops;
};

/// Reads and checks a route file. Throws RouteError.
RouteSpec readRouteFile(const std::string& path);
/// The same from TOML text; `source` names it in errors.
[[nodiscard]] RouteSpec parseRoute(const std::string& toml_text, const std::string& source);

}  // namespace airtube::route
