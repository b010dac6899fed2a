#pragma once
/// @file
/// The in-process flight of a mission in a world (what airtube-fly runs): the core set up from
/// the mission, the plant from the world, the flight flown, its run folder written.

#include <cmath>
#include <string>

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/mission/mission_config.hpp"
#include "airtube/world/world_config.hpp"
#include "flight.hpp"
#include "flight_report.hpp"

namespace airtube::fly {

/// What the in-process flight adds to the mission and the world.
struct InProcessOptions {
  std::string out_dir;  ///< empty: runs/ROUTE-PLANT-PROFILE
  bool no_plots = false, quiet = false;
  bool use_float = false;  ///< the single-precision core (the float images')
  bool esc_chain = false;  ///< through the DShot frames and the ESC model
  double after_landing_s = FlightOptions{}.after_landing_s;
  double nav_latency_ms = -1;  ///< compensated by the core; negative: the grade's
  double tube_weight = NAN;    ///< L1 penalty per m outside the tube; NaN: the profile's
  double disturbance_gain = control::MpcConfig{}.disturbance_gain;
  double rotor_disk_area_m2 = ReportContext{}.rotor_disk_area_m2;
};

/// Flies `mission` in `world` in this process and writes the run folder. The exit code: 0 when
/// the report is written, 2 for a mission or world that cannot be flown, 3 when the route or the
/// run folder fails, 4 when the plots fail, 5 when the vehicle crashed.
[[nodiscard]] int flyInProcess(mission::MissionConfig mission, world::WorldConfig world,
                               const InProcessOptions& options);

}  // namespace airtube::fly
