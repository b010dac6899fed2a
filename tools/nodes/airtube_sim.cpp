// airtube-sim: the simulator as a process: the LCM node of sim/sim_node.hpp (the nonlinear plant
// in lockstep or real time), its command line, and the multicast check.
#include <chrono>
#include <iostream>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/link_security_options.hpp"
#include "airtube/hil/sim_node.hpp"
#include "airtube/route/speed_plan_cli.hpp"
#include "airtube/world/world_config.hpp"

namespace {

using namespace airtube;
using Clock = std::chrono::steady_clock;
using hil::SimOptions;

std::string multicastHint() {
  return "\n  UDP multicast does not work here. As root, route it over loopback:\n"
         "    ip route add 224.0.0.0/4 dev lo\n"
         "  (or use another LCM URL, e.g. --lcm-url memq:// inside one process).";
}

/// Receives the loopback check's message (at namespace scope: LCM's subscription template and
/// UBSan's vptr check disagree about classes local to a function).
struct LoopbackCatcher {
  bool got = false;
  void on(const lcm::ReceiveBuffer*, const std::string&) { got = true; }
};

/// Publishes a heartbeat on a private channel and waits up to 2 s for it to come back.
bool checkLoopback(lcm::LCM& lcm, const SimOptions& o) {
  LoopbackCatcher catcher;
  const std::string channel = o.prefix + "LCM_CHECK";
  lcm::Subscription* sub = lcm.subscribe(channel, &LoopbackCatcher::on, &catcher);
  airtube::heartbeat_t hb{};
  const auto start = Clock::now();
  while (!catcher.got && std::chrono::duration<double>(Clock::now() - start).count() < 2.0) {
    lcm.publish(channel, &hb);
    lcm.handleTimeout(100);
  }
  lcm.unsubscribe(sub);
  if (!catcher.got) {
    std::cerr << "airtube-sim: a message published on " << o.url << " did not come back."
              << multicastHint() << "\n";
  }
  return catcher.got;
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-sim: the nonlinear plant over LCM, in lockstep with the flight computer "
      "and the ESC bridge."};
  SimOptions o;
  app.add_option("--lcm-url", o.url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", o.prefix, "channel prefix")->capture_default_str();
  app.add_option("--max-time", o.max_time_s, "simulated seconds at most")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--hang-at", o.hang_at_s,
                 "fault injection: at this simulated time stop sending anything until killed "
                 "(lockstep; for the restart tests)")
      ->check(airtube::cli::NonNegativeNumber);
  std::string state_fault;
  app.add_option("--state-fault", state_fault,
                 "fault injection of the state source: zeros-new-run@T (1 s of zero states of "
                 "another run beside the real ones), bad-state@T (the state at T reads 0.2 m, at "
                 "rest), freeze@T (the state of T again and again; --realtime), stop-above@H (no "
                 "state once higher than H m; --realtime), pause@T (nothing for 3 s of wall time; "
                 "lockstep); several separated by commas");
  app.add_option("--end-on-ground", o.end_on_ground_s,
                 "real time: end the run this many seconds after the vehicle came to rest on the "
                 "ground from the air (for the state-source faults)")
      ->check(airtube::cli::NonNegativeNumber);
  app.add_option("--step-timeout", o.step_timeout_s, "wall seconds to wait for one step's forces")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--retry-ms", o.retry_ms, "publish the state again after this long")
      ->check(airtube::cli::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--start-timeout", o.start_timeout_s, "wall seconds to wait for the peers")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  airtube::route::SpeedPlanCli drag_options;
  airtube::route::addDragOptions(app, drag_options);
  world::WorldConfig world;  // the plant's part: the link's is airtube-hil's
  world::addWorldOptions(app, world, world::kPlantPart);
  app.add_option("--max-rate", o.max_rate_hz,
                 "lockstep: at most this many steps a wall second (0: as fast as possible)")
      ->check(airtube::cli::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--record", o.record_path,
                 "write the flight record (every message of the prefix, LCM log format) from "
                 "this process; in lockstep a step ends only once the record holds all of it");
  bool record_without_command = false;
  app.add_flag("--record-without-command", record_without_command,
               "a step's record is complete without an ESC_COMMAND message");
  app.add_flag("--recorder", o.wait_for_recorder,
               "lockstep: end each step only once airtube-recorder has acknowledged that its "
               "log holds all of it (the record then loses nothing, whatever the load)");
  app.add_option("--recorder-retry-ms", o.recorder_retry_ms,
                 "with --recorder: publish the state again after this long with the forces but "
                 "no acknowledgement")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--realtime", o.realtime,
               "run on the wall clock (one period per 100 ms) instead of lockstep");
  app.add_flag("--quiet", o.quiet, "no summary");
  bool check_world = false;
  app.add_flag("--check-world", check_world,
               "only check the world's options (each item can be flown over LCM), then exit: "
               "the launcher asks before it starts anything");
  bool check_only = false;
  app.add_flag("--check-lcm", check_only,
               "only check that a message published on the URL comes back (multicast on this "
               "machine works), then exit");
  airtube::hil::LinkSecurityOptions security_options;
  airtube::cli::addLinkSecurityOptions(app, security_options);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  if (record_without_command) o.record_expects_command = false;
  if (!state_fault.empty()) {
    std::string error;
    if (!sim::parseStateFaults(state_fault, o.state_faults, error)) {
      std::cerr << "airtube-sim: --state-fault " << error << "\n";
      return 2;
    }
    for (const sim::StateFault& f : o.state_faults) {
      if (f.needsRealTime() && !o.realtime) {
        std::cerr << "airtube-sim: --state-fault " << state_fault
                  << ": freeze and stop-above need --realtime (a lockstep simulator steps on "
                     "the answers to its states)\n";
        return 2;
      }
      if (f.kind == sim::StateFault::Kind::kPause && o.realtime) {
        std::cerr << "airtube-sim: --state-fault " << state_fault
                  << ": pause is for lockstep (in real time, stop-above or freeze)\n";
        return 2;
      }
    }
  }
  std::string world_error;
  if (!world::finishWorld(world, world_error) ||
      !(world_error = world::unsupportedOn(world, world::FlightKind::kLcm)).empty()) {
    std::cerr << "airtube-sim: " << world_error << "\n";
    return 2;
  }
  if (check_world) return 0;
  o.inertia = world.inertia;
  o.wind = world.wind;
  o.nav_grade = world.navGrade();
  o.nav_seed = world.nav_seed;
  o.motors = world.motors;
  o.mass_scale = world.mass_scale;
  o.inertia_scale = world.inertia_scale;
  o.nav_jump_from_s = world.nav_jump_from_s;
  o.nav_jump_s = world.nav_jump_s;
  o.nav_jump_m = world.nav_jump_m;
  o.aero.airspeed_drag = drag_options.drag == "on";
  o.aero.drag_area_m2 = drag_options.speed.drag_area_m2;
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::cerr << "airtube-sim: cannot open LCM at " << o.url
              << (o.url.rfind("udpm", 0) == 0 ? multicastHint() : std::string()) << "\n";
    return 3;
  }
  if (check_only) return checkLoopback(lcm, o) ? 0 : 5;
  // The vehicle as built: the controller's, with the spread asked for (as airtube-fly's plant).
  auto params = sim::Params::withInertia(
      o.inertia == "table1" ? model::InertiaSet::kTable1 : model::InertiaSet::kMotorPointMasses);
  params.mass_kg *= world.mass_scale;
  params.jxx_kgm2 *= world.inertia_scale;
  params.jyy_kgm2 *= world.inertia_scale;
  params.jzz_kgm2 *= world.inertia_scale;
  airtube::hil::LinkSecurity security;
  if (!airtube::hil::resolveLinkSecurity(security_options, "airtube-sim", security)) return 2;
  hil::SimulatorNode simulator(lcm, o, params, airtube::hil::keysOrNull(security));
  return simulator.run();
}
