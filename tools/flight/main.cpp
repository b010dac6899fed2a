// airtube-fly: flies a route in one process, the firmware MPC controller against the linear or
// the nonlinear plant, and writes a run folder (report.json, trajectory.csv, reference.csv,
// PNG plots): the options, then fly::flyInProcess (fly_mission.hpp).
#include <cmath>
#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"
#include "airtube/mission/mission_config.hpp"
#include "airtube/world/world_config.hpp"
#include "fly_mission.hpp"

int main(int argc, char** argv) {
  using namespace airtube;
  cli::CommandLine app{
      "airtube-fly: flies a route with the firmware MPC controller in one process (no LCM) and "
      "writes a run folder: report.json, trajectory.csv, reference.csv and PNG plots. Exit code: 0 "
      "when the report is written (completed or not), 2 on bad options, 3 when the route or the "
      "run folder fails, 4 when the plots fail, 5 when the vehicle crashed (report.json says "
      "how)."};
  mission::MissionConfig mission;
  mission.route_file = cli::dataFile("routes/bay_area.toml");
  mission.landing_tolerance_m = fly::FlightOptions{}.landing_tolerance_m;
  world::WorldConfig world;
  fly::InProcessOptions o;
  mission::addMissionOptions(app, mission, mission::MissionOptions::kAll);
  app.add_option("--out", o.out_dir, "run folder (default runs/ROUTE-PLANT-PROFILE)");
  world::addWorldOptions(app, world, world::kWholeWorld);
  app.add_options_file("--options-file",
                       "the mission's and the world's options (any of this program's) from a TOML "
                       "file: each key an option's long name, e.g. tube-radius = 8, motor-scale = "
                       "[0.95, 1, 1.03, 0.97], stop-motor = \"1@40\"; the command line wins");
  app.add_option("--rotor-disk-area", o.rotor_disk_area_m2,
                 "rotor disk area in m^2 for the momentum-theory energy")
      ->check(cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--tube-weight", o.tube_weight,
                 "L1 penalty per m outside the tube (default: the profile's, 1e4 or 1e7 seed)")
      ->check(cli::PositiveNumber);
  app.add_flag("--esc-chain", o.esc_chain,
               "fly through the DShot frames and the ESC model, as the LCM flight does");
  app.add_option("--after-landing", o.after_landing_s,
                 "seconds the plant keeps running after the disarm (fly-away check)")
      ->check(cli::Range(0.0, 600.0))
      ->capture_default_str();
  app.add_flag("--float", o.use_float,
               "fly the single-precision controller (the core of the float firmware images, "
               "e.g. the Cortex-M4F's)");
  app.add_option("--nav-latency-ms", o.nav_latency_ms,
                 "the latency the flight computer compensates (default: the grade's)")
      ->check(cli::Range(0.0, 100.0));
  app.add_option("--disturbance-gain", o.disturbance_gain,
                 "the offset-free estimator's gain a step (0 turns it off)")
      ->check(cli::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--no-plots", o.no_plots, "do not draw the PNG plots");
  app.add_flag("--quiet", o.quiet, "no progress bar");
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  return fly::flyInProcess(mission, world, o);
}
