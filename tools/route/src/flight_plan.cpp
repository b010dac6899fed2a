#include "airtube/route/flight_plan.hpp"

#include <cmath>
#include <cstring>

namespace airtube::route {

RouteDescription makeRouteDescription(const LocalRoute& route, const std::string& source,
                                      const SpeedPlanOptions& speed) {
  RouteDescription d;
  if (route.stops.size() > static_cast<std::size_t>(kMaxStops)) {
    throw RouteError(source + ": " + std::to_string(route.stops.size()) +
                     " stops; the firmware holds at most " + std::to_string(kMaxStops));
  }
  d.num_stops = static_cast<int>(route.stops.size());
  for (int i = 0; i < d.num_stops; ++i) {
    const LocalStop& s = route.stops[static_cast<std::size_t>(i)];
    if (s.name.size() > static_cast<std::size_t>(kMaxStopNameLength)) {
      throw RouteError(source + ": stop " + std::to_string(i + 1) + " name \"" + s.name +
                       "\" is longer than " + std::to_string(kMaxStopNameLength) + " characters");
    }
    std::memcpy(d.stop_name[i], s.name.c_str(), s.name.size() + 1);
    d.stop[i] = Point3{s.x_m, s.y_m, 0.0};
    if (s.via.size() > static_cast<std::size_t>(kMaxViaPerLeg)) {
      throw RouteError(source + ": stop \"" + s.name + "\" has " + std::to_string(s.via.size()) +
                       " via points; the firmware holds at most " + std::to_string(kMaxViaPerLeg));
    }
    d.num_via[i] = static_cast<int>(s.via.size());
    for (std::size_t v = 0; v < s.via.size(); ++v) {
      d.via[i][v] = Point3{s.via[v].x_m, s.via[v].y_m, s.via[v].alt_m};
    }
  }
  const RouteSpec& spec = route.spec;
  d.limits.cruise_altitude_m = spec.cruise_altitude_m;
  d.limits.cruise_speed_mps = spec.cruise_speed_mps;
  d.limits.max_accel_mps2 = spec.max_accel_mps2;
  d.limits.max_climb_mps = spec.max_climb_mps;
  d.limits.dwell_s = spec.dwell_s;
  d.limits.forecast_wind_east_mps =
      speed.forecast_wind_east_mps.value_or(spec.forecast_wind_east_mps);
  d.limits.forecast_wind_north_mps =
      speed.forecast_wind_north_mps.value_or(spec.forecast_wind_north_mps);
  if (speed.drag) {
    const double values[] = {speed.drag_area_m2, speed.air_density_kgpm3, speed.mass_kg};
    for (double v : values) {
      if (!std::isfinite(v) || v <= 0) {
        throw RouteError(source +
                         ": the speed plan's drag area, air density and mass must be "
                         "positive and finite");
      }
    }
    d.limits.drag_per_mass_1pm = 0.5 * speed.air_density_kgpm3 * speed.drag_area_m2 / speed.mass_kg;
    d.limits.tilt_limit_deg = speed.tilt_limit_deg;
    d.limits.tilt_margin_deg = speed.tilt_margin_deg;
  } else {
    d.limits.drag_per_mass_1pm = 0;
    d.limits.tilt_limit_deg = 0;
  }
  return d;
}

void buildPlan(const LocalRoute& route, const std::string& source, RoutePlan& plan,
               const SpeedPlanOptions& speed) {
  const RouteDescription d = makeRouteDescription(route, source, speed);
  const PlanError e = plan.build(d);
  if (e != PlanError::kOk)
    throw RouteError(source + ": cannot build the flight plan: " + toString(e));
}

RouteDescription loadRouteDescription(const std::string& file, LocalRoute& local,
                                      const SpeedPlanOptions& speed) {
  local = projectRoute(readRouteFile(file));
  return makeRouteDescription(local, file, speed);
}

LocalRoute loadRoute(const std::string& file, RoutePlan& plan, const SpeedPlanOptions& speed) {
  LocalRoute local = projectRoute(readRouteFile(file));
  buildPlan(local, file, plan, speed);
  return local;
}

}  // namespace airtube::route
