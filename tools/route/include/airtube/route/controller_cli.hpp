#pragma once
/// @file
/// --controller tracking|contouring and the progress decision's settings, the same in every
/// program that sets up a controller (airtube-fly, airtube-fc, airtube-hil's serial mode) or
/// reports one (airtube-report): one spelling, one meaning.

#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/control/mpc_config.hpp"

namespace airtube::route {

struct ControllerCli {
  std::string controller = "tracking";
  double time_energy_weight = 1.0;
  double jerk_limit_mps3 = 2.0;
};

/// Adds --controller alone (tracking or contouring); `what` is the help text's start.
inline void addControllerChoice(airtube::cli::CommandLine& app, std::string& controller,
                                const std::string& what) {
  app.add_option("--controller", controller, what)
      ->check(airtube::cli::IsMember({"tracking", "contouring"}))
      ->capture_default_str();
}

/// Adds --controller, --time-energy-weight and --jerk-limit.
inline void addControllerOptions(airtube::cli::CommandLine& app, ControllerCli& c) {
  addControllerChoice(app, c.controller,
                      "tracking (the plan's timed reference, the seed paper's) or contouring "
                      "(progress along the path decided by its own MPC under the comfort limits; "
                      "the tube in the path's frame)");
  app.add_option(
         "--time-energy-weight", c.time_energy_weight,
         "contouring: 0 = minimum energy, 1 = minimum time (docs/path-frame-and-contouring.md)")
      ->check(airtube::cli::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--jerk-limit", c.jerk_limit_mps3,
                 "contouring: comfort limit on the jerk along the track, m/s^3")
      ->check(airtube::cli::Range(0.1, 20.0))
      ->capture_default_str();
}

/// Sets the controller's choice in `config`, and the vehicle's drag area and the air density for
/// the contouring controller's energy model. (Its speed and acceleration limits are capped by
/// the route's own in the firmware, ProgressMpc::preparePath.)
inline void applyControllerOptions(const ControllerCli& c, double drag_area_m2,
                                   double air_density_kgpm3, control::MpcConfig& config) {
  config.controller = c.controller == "contouring" ? control::ControllerKind::kContouring
                                                   : control::ControllerKind::kTracking;
  control::ProgressConfig& p = config.progress;
  p.time_energy_weight = c.time_energy_weight;
  p.limits.jerk_mps3 = c.jerk_limit_mps3;
  p.drag_area_m2 = drag_area_m2;
  p.air_density_kgpm3 = air_density_kgpm3;
}

}  // namespace airtube::route
