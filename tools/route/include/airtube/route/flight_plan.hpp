#pragma once
/// @file
/// From a projected route (host, heap) to the firmware's fixed-capacity route description and
/// plan. Capacity problems are reported as RouteError naming the file, the stop and the limit.

#include <optional>
#include <string>

#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/route/local_route.hpp"

namespace airtube::route {

/// How the speed plan sees the vehicle and the weather (docs/flying.md "Speed plan"): the plan's
/// drag per unit mass k = 1/2 rho CdA / m, the forecast wind, the tilt limit. Every program that
/// builds or loads a plan (airtube-fly, airtube-fc, airtube-hil, airtube-report) must be given the
/// same options (speed_plan_cli.hpp), so that they all see the flight computer's plan.
struct SpeedPlanOptions {
  bool drag = true;           ///< false: the seed paper's plan (no drag, no tilt check)
  double drag_area_m2 = 1.5;  ///< the vehicle's Cd A (the plant's default, sim/aero.hpp)
  double air_density_kgpm3 = 1.225;
  double mass_kg = 800;
  /// Unset: the route file's forecast (forecast_wind_east_mps, forecast_wind_north_mps).
  std::optional<double> forecast_wind_east_mps, forecast_wind_north_mps;
  double tilt_limit_deg = 30;  ///< the controller's attitude limit; 0: no tilt check
  double tilt_margin_deg = 5;  ///< kept below it for gusts and tracking (docs/flying.md)
};

/// The firmware's description of `route`: stops, via points (their alt_m as z), the route's
/// limits and its speed plan's inputs. `source` names the route in errors. Throws RouteError.
RouteDescription makeRouteDescription(const LocalRoute& route, const std::string& source,
                                      const SpeedPlanOptions& speed = {});

/// Builds the plan of `route` into `plan`. Throws RouteError with the plan's error.
void buildPlan(const LocalRoute& route, const std::string& source, RoutePlan& plan,
               const SpeedPlanOptions& speed = {});

/// Reads, checks and projects a route file into `local` and returns the firmware's description
/// of it (what the flight computer's core loads). Throws RouteError.
[[nodiscard]] RouteDescription loadRouteDescription(const std::string& file, LocalRoute& local,
                                                    const SpeedPlanOptions& speed = {});

/// Reads, checks and projects a route file and builds its plan. Throws RouteError.
[[nodiscard]] LocalRoute loadRoute(const std::string& file, RoutePlan& plan,
                                   const SpeedPlanOptions& speed = {});

}  // namespace airtube::route
