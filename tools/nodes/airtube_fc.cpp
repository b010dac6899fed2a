// airtube-fc: the flight computer as a process. The firmware's FlightCore (route plan, MPC,
// ESC arming, failsafe ladder) behind the thin LCM node of hil/fc_node.hpp. It lives beside
// the serial bridge, the other transport that speaks for the flight computer.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"
#include "airtube/cli/link_security_options.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/fc_node.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission/mission_config.hpp"
#include "airtube/mission_t.hpp"
#include "airtube/route/tube_frame_cli.hpp"
#include "airtube/sim/navigation.hpp"

namespace {

using namespace airtube;

// The firmware's core, in static storage as on the flight computer.
app::FlightCore<double> g_core;

/// A flight computer reset in flight, with no route: asks the bridge for it (heartbeats that
/// say it is starting) and takes the first mission it hands over on ROUTE_HANDOVER, signed by
/// the bridge, its route's CRC-32 checked. False, said why, after `timeout_s`.
bool receiveHandedRoute(lcm::LCM& lcm, const std::string& prefix, const hil::KeyRing* keys,
                        hil::Computer computer, double timeout_s, mission::MissionConfig& out,
                        std::int64_t& dropped, std::string& error) {
  static airtube::mission_t handed;  // static: 8 KiB of route text
  struct Receiver {
    hil::SignedBus* bus;
    bool got = false;
    void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      if (!got && bus->receive(rbuf, channel, link::SenderId::kBridge, handed)) got = true;
    }
  };
  const hil::Channels ch{prefix};
  hil::SignedBus bus(lcm, keys,
                     computer == hil::Computer::kB ? link::SenderId::kStandbyComputer
                                                   : link::SenderId::kFlightComputer);
  Receiver receiver{&bus};
  lcm::Subscription* sub = lcm.subscribe(ch.routeHandover(), &Receiver::on, &receiver);
  std::int64_t seq = 0;
  const std::int64_t boot_id = hil::wallUtime();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  auto next_ask = std::chrono::steady_clock::now();
  while (!receiver.got && std::chrono::steady_clock::now() < until) {
    if (std::chrono::steady_clock::now() >= next_ask) {
      hil::publishHeartbeat(bus, ch.fcHeartbeat(computer), hil::Process::kFlightComputer,
                            hil::ProcessState::kStarting, -1, seq, boot_id);
      next_ask += std::chrono::milliseconds(50);
    }
    lcm.handleTimeout(10);
  }
  lcm.unsubscribe(sub);
  dropped = bus.counters().dropped();
  if (!receiver.got) {
    error = "no route handed over by the bridge within " + std::to_string(timeout_s) + " s";
    return false;
  }
  return mission::fromRecord(handed, out, error);  // the CRC-32 checked there
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-fc: the flight computer over LCM: the firmware's flight core (route "
      "plan, MPC controller, ESC arming, failsafe ladder) behind a thin LCM node."};
  std::string url = hil::kDefaultLcmUrl, prefix = hil::kDefaultPrefix;
  mission::MissionConfig mission;
  mission.route_file = airtube::cli::dataFile("routes/bay_area.toml");
  mission::addMissionOptions(app, mission, mission::MissionOptions::kAll);
  double idle_timeout_s = 30, stale_limit_s = 0.3;
  bool quiet = false;
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", prefix, "channel prefix")->capture_default_str();
  app.add_option("--idle-timeout", idle_timeout_s, "exit when nothing arrives for this long (s)")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stale-limit", stale_limit_s,
                 "no state for this long (s, wall clock) starts the failsafe descent")
      ->check(airtube::cli::Range(0.05, 10.0))
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "no summary");
  std::string nav_grade = "truth";
  app.add_option("--nav-grade", nav_grade,
                 "the navigation unit the states come from (truth, gnss-ins or rtk; "
                 "docs/flying.md): the core compensates its documented latency")
      ->check(airtube::cli::IsMember({"truth", "gnss-ins", "rtk"}))
      ->capture_default_str();
  double nav_latency_ms = -1;
  app.add_option("--nav-latency-ms", nav_latency_ms,
                 "the latency the core compensates instead (default: the grade's)")
      ->check(airtube::cli::Range(0.0, 100.0));
  std::string computer_name = "a";
  app.add_option("--computer", computer_name,
                 "which flight computer of a hot standby this is: a (commands first; the only "
                 "one without a standby) or b (the standby: signs with its own key, publishes "
                 "on the _B channels)")
      ->check(airtube::cli::IsMember({"a", "b"}))
      ->capture_default_str();
  double die_at_s = -1;
  app.add_option("--die-at", die_at_s,
                 "fault injection: the process kills itself (SIGKILL, no last word) on the first "
                 "state at or after this simulated time (s), before answering it")
      ->check(airtube::cli::NonNegativeNumber);
  double reset_at_s = -1;
  app.add_option("--reset-at", reset_at_s,
                 "fault injection: the computer resets on the first state at or after this "
                 "simulated time (s), before answering it: the process replaces itself with a "
                 "fresh one (no memory, a new boot id) told by --rejoin that it was reset")
      ->check(airtube::cli::NonNegativeNumber);
  double boot_ms = 0;
  app.add_option("--reset-boot-ms", boot_ms,
                 "fault injection with --reset-at: the computer after its reset boots for this "
                 "long (simulated time) before it hears states again")
      ->check(airtube::cli::Range(0.0, 60000.0));
  double booting_until_s = -1;
  app.add_option("--booting-until", booting_until_s,
                 "with --rejoin: states before this simulated time (s) are not heard (the "
                 "computer is still booting; --reset-at sets it)")
      ->check(airtube::cli::NonNegativeNumber);
  std::string command_bias;
  app.add_option("--command-bias", command_bias,
                 "fault injection: N@S: from simulated time S, motor 1's command is N newtons more "
                 "than the core computed (a computer that computes wrongly: a hot standby's "
                 "selector finds the two disagreeing)");
  bool route_from_bridge = false;
  app.add_flag("--route-from-bridge", route_from_bridge,
               "with --rejoin: the route is the one the bridge hands over (airtube-hil "
               "--hand-over-route: signed, its CRC-32 checked), not the route file's");
  bool rejoin = false;
  app.add_flag("--rejoin", rejoin,
               "this computer was reset in flight (its reset cause): it rejoins the flight under "
               "way at the states' mission time, with the ESCs taken as running, instead of "
               "starting one (tracking controller only)");
  hil::LinkSecurityOptions security_options;
  cli::addLinkSecurityOptions(app, security_options);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  static hil::LinkSecurity security;  // static: the keyed hash states stay off the stack
  if (!hil::resolveLinkSecurity(security_options, "airtube-fc", security)) return 2;

  const hil::Computer computer = computer_name == "b" ? hil::Computer::kB : hil::Computer::kA;
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "airtube-fc: cannot open LCM at " << url << "\n";
    return 3;
  }
  route::RouteDescription description;
  route::LocalRoute local;
  static airtube::mission_t record;  // static: 8 KiB of route text
  std::string error;
  if (rejoin && route_from_bridge) {
    // Reset in flight, with no route: the bridge's, signed and CRC-checked.
    std::int64_t dropped = 0;
    if (!receiveHandedRoute(lcm, prefix, hil::keysOrNull(security), computer, 5.0, mission, dropped,
                            error)) {
      std::cerr << "airtube-fc: reset in flight: " << error << "\n";
      return 2;
    }
    try {
      description = mission::describeMission(mission, local);
    } catch (const route::RouteError& e) {
      std::cerr << "airtube-fc: the route handed over: " << e.what() << "\n";
      return 2;
    }
    if (!mission::toRecord(mission, record, error)) {
      std::cerr << "airtube-fc: " << error << "\n";
      return 2;
    }
    std::fprintf(stderr,
                 "airtube-fc: reset in flight: the route handed over by the bridge (signed, "
                 "CRC-32 checked; %lld messages dropped meanwhile for their signature)\n",
                 static_cast<long long>(dropped));
  } else if (!mission::loadMission(mission, local, description, error) ||
             !mission::toRecord(mission, record, error)) {
    std::cerr << "airtube-fc: " << error << "\n";
    return 2;
  }
  app::CoreConfig core_config;
  core_config.stale_limit_s = stale_limit_s;
  core_config.nav.latency_s = nav_latency_ms >= 0
                                  ? nav_latency_ms * 1e-3
                                  : sim::navErrorLevels(sim::navGradeFromName(nav_grade)).latency_s;
  g_core.configure(core_config);
  const control::MpcConfig config = mission::controllerConfig(mission);
  const app::RouteLoad load = g_core.loadRoute(description, config, mission.landing_tolerance_m);
  if (load != app::RouteLoad::kOk) {
    std::cerr << "airtube-fc: route " << mission.route_file << ": " << app::toString(load) << " ("
              << route::toString(g_core.planError()) << "; "
              << control::toString(g_core.setupError()) << ")\n";
    return 2;
  }
  if (rejoin) {
    if (g_core.controller().contouring()) {
      std::cerr << "airtube-fc: --rejoin flies the tracking controller only (the contouring "
                   "progress has no clock to rejoin at)\n";
      return 2;
    }
    g_core.rejoinAfterReset(0);  // the simulator's run starts at utime 0
    std::fprintf(stderr, "airtube-fc: reset in flight: rejoining with the route of %s\n",
                 mission.route_file.c_str());
  }
  hil::FlightComputerNode node(lcm, prefix, g_core, hil::keysOrNull(security), computer);
  if (!command_bias.empty()) {
    const auto at = command_bias.find('@');
    char* end_n = nullptr;
    char* end_s = nullptr;
    const double bias_n = std::strtod(command_bias.c_str(), &end_n);
    const double from_s =
        at == std::string::npos ? -1 : std::strtod(command_bias.c_str() + at + 1, &end_s);
    if (at == std::string::npos || end_n != command_bias.c_str() + at || !(from_s >= 0) ||
        end_s == nullptr || *end_s != '\0' || !std::isfinite(bias_n)) {
      std::cerr << "airtube-fc: --command-bias wants NEWTONS@SECONDS, got '" << command_bias
                << "'\n";
      return 2;
    }
    node.setCommandBias(from_s, bias_n);
  }
  if (reset_at_s >= 0) {
    // The command line of the computer after its reset: the same, told that it was reset.
    static std::vector<std::string> words;
    for (int i = 0; i < argc; ++i) {
      const std::string word = argv[i];
      if (word == "--reset-at" || word == "--booting-until") {
        ++i;  // and its value
      } else if (word.rfind("--reset-at=", 0) != 0 && word.rfind("--booting-until=", 0) != 0 &&
                 word != "--rejoin") {
        words.push_back(word);
      }
    }
    words.push_back("--rejoin");
    const auto reset_at_utime = static_cast<std::int64_t>(std::llround(reset_at_s * 1e6));
    node.setBeforeState([reset_at_utime, boot_ms](std::int64_t state_utime) {
      if (state_utime < reset_at_utime) return true;
      std::fprintf(stderr, "airtube-fc: --reset-at: reset at the state of t = %.2f s\n",
                   static_cast<double>(state_utime) * 1e-6);
      std::fflush(stderr);
      char until[32];
      std::snprintf(until, sizeof until, "%.6f",
                    static_cast<double>(state_utime) * 1e-6 + boot_ms * 1e-3);
      words.push_back("--booting-until");
      words.push_back(until);
      std::vector<char*> args;
      for (auto& w : words) args.push_back(w.data());
      args.push_back(nullptr);
      ::execv("/proc/self/exe", args.data());
      std::perror("airtube-fc: --reset-at: execv");
      std::_Exit(5);
      return false;
    });
  }
  if (rejoin && booting_until_s > 0) {
    const auto booted_utime = static_cast<std::int64_t>(std::llround(booting_until_s * 1e6));
    node.setBeforeState(
        [booted_utime](std::int64_t state_utime) { return state_utime >= booted_utime; });
  }
  if (die_at_s >= 0) {
    const auto die_at_utime = static_cast<std::int64_t>(std::llround(die_at_s * 1e6));
    node.setBeforeState([die_at_utime](std::int64_t state_utime) {
      if (state_utime < die_at_utime) return true;
      std::fprintf(stderr, "airtube-fc: --die-at: killed at the state of t = %.2f s\n",
                   static_cast<double>(state_utime) * 1e-6);
      std::fflush(stderr);
      ::raise(SIGKILL);
      return false;
    });
  }
  node.setMission(record);
  const int rc = node.run(idle_timeout_s, url);
  if (!quiet) std::fprintf(stderr, "%s\n", node.summary().c_str());
  if (rc != 0) return rc;
  return g_core.finished() ? 0 : 4;
}
