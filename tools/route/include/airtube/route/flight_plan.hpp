#pragma once
/// @file
/// From a projected route (host, heap) to the firmware's fixed-capacity route description and
/// plan. Capacity problems are reported as RouteError naming the file, the stop and the limit.

#include <string>

#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/route/local_route.hpp"

namespace airtube::route {

/// The firmware's description of `route`: stops, via points (their alt_m as z), the route's
/// limits. `source` names the route in errors. Throws RouteError.
RouteDescription makeRouteDescription(const LocalRoute& route, const std::string& source);

/// Builds the plan of `route` into `plan`. Throws RouteError with the plan's error.
void buildPlan(const LocalRoute& route, const std::string& source, RoutePlan& plan);

/// Reads, checks and projects a route file into `local` and returns the firmware's description
/// of it (what the flight computer's core loads). Throws RouteError.
RouteDescription loadRouteDescription(const std::string& file, LocalRoute& local);

/// Reads, checks and projects a route file and builds its plan. Throws RouteError.
LocalRoute loadRoute(const std::string& file, RoutePlan& plan);

}  // namespace airtube::route
