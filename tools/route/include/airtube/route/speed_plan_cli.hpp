#pragma once
/// @file
/// The speed plan's options (docs/flying.md "Speed plan"), the same in every program that builds or
/// loads a plan, and --drag in the simulator too: one spelling, one meaning.

#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/route/flight_plan.hpp"

namespace airtube::route {

/// The options as typed; toSpeedPlan() turns them into SpeedPlanOptions after parsing.
struct SpeedPlanCli {
  std::string drag = "on";
  bool no_tilt_check = false;
  SpeedPlanOptions speed;
};

/// --drag on|off and --drag-area (what a plant needs too).
inline void addDragOptions(airtube::cli::CommandLine& app, SpeedPlanCli& o) {
  app.add_option("--drag", o.drag,
                 "airspeed drag: on, or off for the seed paper's model (no drag, no tilt check "
                 "in the speed plan)")
      ->check(airtube::cli::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--drag-area", o.speed.drag_area_m2, "the vehicle's drag area Cd A, m^2")
      ->check(airtube::cli::Range(0.1, 50.0))
      ->capture_default_str();
}

/// --drag, --drag-area, the forecast wind and the tilt margin.
inline void addSpeedPlanOptions(airtube::cli::CommandLine& app, SpeedPlanCli& o) {
  addDragOptions(app, o);
  app.add_option("--forecast-wind-east", o.speed.forecast_wind_east_mps,
                 "forecast mean wind toward east for the speed plan, m/s (default: the route "
                 "file's forecast_wind_east_mps, else 0)")
      ->check(airtube::cli::Range(-60.0, 60.0));
  app.add_option("--forecast-wind-north", o.speed.forecast_wind_north_mps,
                 "forecast mean wind toward north for the speed plan, m/s (default: the route "
                 "file's, else 0)")
      ->check(airtube::cli::Range(-60.0, 60.0));
  app.add_option("--tilt-margin-deg", o.speed.tilt_margin_deg,
                 "the speed plan keeps the tilt it needs this far below the attitude limit")
      ->check(airtube::cli::Range(0.0, 20.0))
      ->capture_default_str();
  app.add_flag("--no-tilt-check", o.no_tilt_check,
               "plan at the cruise and climb limits only, as before the speed plan (for "
               "comparison: the drag feed-forward stays)");
}

/// The options for the plan; `attitude_limit_deg` is the controller's (0: none, and then no
/// tilt check either).
inline SpeedPlanOptions toSpeedPlan(const SpeedPlanCli& o, double attitude_limit_deg) {
  SpeedPlanOptions s = o.speed;
  s.drag = o.drag == "on";
  s.tilt_limit_deg = o.no_tilt_check ? 0 : attitude_limit_deg;
  return s;
}

}  // namespace airtube::route
