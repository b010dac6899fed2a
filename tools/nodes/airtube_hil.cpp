// airtube-hil: the ESC bridge as a process: the LCM node of hil/esc_bridge_node.hpp, and in
// processor-in-the-loop mode the serial link to the firmware image (serial_bridge.hpp).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"
#include "airtube/cli/link_security_options.hpp"
#include "airtube/hil/esc_bridge_node.hpp"
#include "airtube/hil/serial_bridge.hpp"
#include "airtube/mission/mission_config.hpp"
#include "airtube/world/world_config.hpp"

using namespace airtube;

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-hil: the ESC bridge. Decodes the flight computer's DShot600 words as "
      "four ESCs (arming, signal loss, thrust curve, lag), publishes motor forces and "
      "telemetry over LCM."};
  hil::BridgeOptions o;
  app.add_option("--lcm-url", o.url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", o.prefix, "channel prefix")->capture_default_str();
  world::WorldConfig world;  // the link's part: the plant's is airtube-sim's
  world::addWorldOptions(app, world, world::kLinkPart);
  app.add_option("--idle-timeout", o.idle_timeout_s, "exit when nothing arrives for this long (s)")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--quiet", o.quiet, "no summary");
  app.add_flag("--realtime", o.realtime,
               "run the ESCs on the bridge's own clock (real-time flights): the 250 ms "
               "signal-loss cut happens even when nothing arrives");
  app.add_flag("--standby", o.standby,
               "a hot standby: take commands from two flight computers (airtube-fc --computer a "
               "and b, each with its own key) and let the command selector choose whose reach "
               "the ESCs (docs/hot-standby.md); lockstep only");
  double step_wait_ms = 0;
  app.add_option("--step-wait-ms", step_wait_ms,
                 "lockstep: a step's period, wall time from its state: a flight computer that has "
                 "not answered by then is missing for that step, and with no command at all the "
                 "ESCs run on without a new frame (their 250 ms signal-loss cut counts), so a "
                 "computer that dies or restarts is felt by the plant (default 100 with "
                 "--standby; without, 0: the step waits for its command)")
      ->check(airtube::cli::Range(0.0, 10000.0));
  app.add_option("--disagreement-bound", o.selector.disagreement_bound_n,
                 "hot standby: the largest difference (N) on any motor force the two may have")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--disagreement-steps", o.selector.disagreement_steps,
                 "hot standby: steps in a row beyond the bound before the verdict is the ladder")
      ->check(airtube::cli::Range(1, 1000))
      ->capture_default_str();
  std::string link_cut;
  app.add_option("--link-cut", link_cut,
                 "fault injection: a|b@T: the link from flight computer A (or B) to the bridge is "
                 "cut for --link-cut-s from simulated time T (needs bounded periods: "
                 "--step-wait-ms or --standby)");
  app.add_option("--link-cut-s", o.link_cut_s, "how long the link is cut (s)")
      ->check(airtube::cli::Range(0.0, 3600.0))
      ->capture_default_str();
  airtube::hil::SerialOptions serial;
  app.add_option("--serial", serial.link.endpoint,
                 "processor in the loop: a serial device PATH[@BAUD] (a board's port, e.g. "
                 "/dev/ttyACM0@921600; raw 8N1, default 115200 baud; reopened when it "
                 "disappears and comes back), the firmware's UART at tcp:HOST:PORT (QEMU's "
                 "-serial tcp server), or file:DIR for the emulator's bulk link "
                 "(DIR/airtube-link.in and .out); the bridge then speaks for the flight computer "
                 "on LCM");
  app.add_flag("--rtscts", serial.link.rtscts,
               "serial device: hardware flow control (RTS/CTS); default none");
  app.add_option("--reconnect-timeout", serial.link.reconnect_timeout_s,
                 "serial device: give up when a device that went away is not back within this "
                 "many seconds")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--connect-timeout", serial.link.connect_timeout_s,
                 "serial mode: wait this long for the firmware's socket or a device that is not "
                 "there yet")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  bool hand_over_route = false;
  app.add_flag("--hand-over-route", hand_over_route,
               "LCM mode: hold the mission (--route ...) and hand it, signed, to a flight computer "
               "reset in flight that asks for it (airtube-fc --rejoin --route-from-bridge)");
  mission::MissionConfig mission;  // serial mode (and --hand-over-route): the mission flown
  mission.route_file = airtube::cli::dataFile("routes/bay_area.toml");
  mission::addMissionOptions(app, mission, mission::MissionOptions::kWithoutProgressSettings);
  app.add_option("--step-log", serial.step_log, "serial mode: CSV of every step's timing");
  app.add_option("--cpu-hz", serial.clock.cpu_hz,
                 "serial mode: the clock of the processor the image stands for (480e6 for the "
                 "STM32H7-class M7, 168e6 for the STM32F405), for the time estimate")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--cycles-per-instruction", serial.clock.cycles_per_instruction,
                 "serial mode: for the time estimate")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--capture-frames", serial.capture_frames,
                 "serial mode, for tests: also write every frame sent to the firmware to FILE");
  app.add_option("--replay-frames", serial.replay_frames,
                 "serial mode, for tests: first send the frames of FILE (another run's "
                 "--capture-frames, at most 16 KiB) to the firmware")
      ->check(airtube::cli::ExistingFile);
  app.add_option("--flood-frames-after", serial.flood_frames_after_s,
                 "serial mode, for tests: from this many seconds after the route, unsigned and "
                 "badly signed state frames at --flood-frames-rate a second")
      ->check(airtube::cli::NonNegativeNumber);
  app.add_option("--flood-frames-rate", serial.flood_frames_rate, "frames a second of the flood")
      ->check(airtube::cli::Range(1.0, 100000.0))
      ->capture_default_str();
  app.add_option("--forge-frames-after", serial.forge_frames_after_s,
                 "serial mode, for tests: send forged route and state frames (unsigned, "
                 "another key, a replay) once a second from this many seconds after the route")
      ->check(airtube::cli::NonNegativeNumber);
  app.add_option("--kill-board-at", serial.kill_board_at_s,
                 "serial mode, fault injection: at the first state at or after this simulated "
                 "time, kill the board's emulator (--board-pid) with SIGKILL")
      ->check(airtube::cli::NonNegativeNumber);
  app.add_option("--reset-board-at", serial.reset_board_at_s,
                 "serial mode, fault injection: at the first state at or after this simulated "
                 "time, the emulator resets the board (system_reset on --board-monitor)")
      ->check(airtube::cli::NonNegativeNumber);
  app.add_option("--board-monitor", serial.board_monitor,
                 "serial mode: the emulator's monitor socket (QEMU -monitor unix:PATH,server)");
  app.add_option("--board-pid", serial.board_pid, "serial mode: the emulator's process id")
      ->check(airtube::cli::Range(1, 1 << 22));
  hil::LinkSecurityOptions security_options;
  cli::addLinkSecurityOptions(app, security_options);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  o.step_wait_s = step_wait_ms * 1e-3;
  if (!link_cut.empty()) {
    const auto at = link_cut.find('@');
    char* end = nullptr;
    const double from_s =
        at == std::string::npos ? -1 : std::strtod(link_cut.c_str() + at + 1, &end);
    const std::string who = link_cut.substr(0, at == std::string::npos ? 0 : at);
    if ((who != "a" && who != "b") || !(from_s >= 0) || end == nullptr || *end != '\0') {
      std::cerr << "airtube-hil: --link-cut wants a@SECONDS or b@SECONDS, got '" << link_cut
                << "'\n";
      return 2;
    }
    o.link_cut_computer = who == "b" ? hil::Computer::kB : hil::Computer::kA;
    o.link_cut_from_s = from_s;
    if (o.link_cut_s <= 0) o.link_cut_s = 2.0;
    if (!o.periodBounded()) {
      std::cerr << "airtube-hil: --link-cut needs bounded periods (--step-wait-ms or --standby): "
                   "in the lossless lockstep a step waits for its command\n";
      return 2;
    }
  }
  if ((o.standby || o.step_wait_s > 0) && o.realtime) {
    std::cerr << "airtube-hil: --standby and --step-wait-ms are for lockstep (not --realtime)\n";
    return 2;
  }
  hil::LinkSecurity security;
  if (!hil::resolveLinkSecurity(security_options, "airtube-hil", security)) return 2;
  std::string world_error;
  if (!world::finishWorld(world, world_error)) {
    std::cerr << "airtube-hil: " << world_error << "\n";
    return 2;
  }
  o.drop_rate = world.drop_rate;
  o.corrupt_rate = world.corrupt_rate;
  o.latency_ms = world.latency_ms;
  o.seed = world.fault_seed;
  o.stop_motor = world.stopped_motor;
  o.stop_at_s = world.stop_at_s;
  if (!serial.link.endpoint.empty() && !link_cut.empty()) {
    std::cerr << "airtube-hil: --link-cut is for flight computers over LCM\n";
    return 2;
  }
  if (serial.reset_board_at_s >= 0 &&
      (serial.link.endpoint.empty() || serial.board_monitor.empty())) {
    std::cerr << "airtube-hil: --reset-board-at needs --serial and --board-monitor\n";
    return 2;
  }
  if (serial.kill_board_at_s >= 0 && (serial.link.endpoint.empty() || serial.board_pid <= 0)) {
    std::cerr << "airtube-hil: --kill-board-at needs --serial and --board-pid\n";
    return 2;
  }
  if (!serial.link.endpoint.empty()) {
    route::LocalRoute local;
    std::string error;
    if (!mission::loadMission(mission, local, serial.route, error)) {
      std::cerr << "airtube-hil: " << error << "\n";
      return 2;
    }
    if (!mission::toRecord(mission, serial.mission, error)) {
      std::cerr << "airtube-hil: " << error << "\n";
      return 2;
    }
  }
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::cerr << "airtube-hil: cannot open LCM at " << o.url << "\n";
    return 3;
  }
  o.lcm_commands = serial.link.endpoint.empty();
  hil::EscBridgeNode bridge(lcm, o, hil::keysOrNull(security));
  if (hand_over_route) {
    if (!serial.link.endpoint.empty()) {
      std::cerr << "airtube-hil: --hand-over-route is for LCM mode (a board gets its route on "
                   "the serial link)\n";
      return 2;
    }
    static route::RouteDescription description;  // static: the plan's description is large
    route::LocalRoute local;
    std::string error;
    if (!mission::loadMission(mission, local, description, error) ||
        !mission::toRecord(mission, serial.mission, error)) {
      std::cerr << "airtube-hil: " << error << "\n";
      return 2;
    }
    bridge.setRouteHandover(serial.mission);
  }
  if (!serial.link.endpoint.empty()) {
    hil::SerialBridge link(serial, bridge.lcm(), hil::Channels{o.prefix},
                           hil::keysOrNull(security));
    return hil::flyBoard(bridge, link);
  }
  return bridge.run();
}
