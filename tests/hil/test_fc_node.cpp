// The flight computer's LCM node in one process over memq://: states answered, repeats answered
// again without a second solve, off-grid and undecodable messages dropped and counted, a forged
// far-future state refused, a simulator restart recognised by the run id, stale states handled
// on the node's clock, and one ESC re-armed alone from telemetry.
#include <catch2/catch.hpp>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/hil/fc_node.hpp"
#include "airtube/hil/lcm_translate.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "test_key.hpp"
#include "test_key_ring.hpp"

using namespace airtube;

namespace {

app::FlightCore<double> g_core;

/// What the node published, as the bridge and the logger would hear it.
struct Listener {
  std::vector<airtube::esc_command_t> commands;
  std::vector<airtube::controller_status_t> statuses;
  void onCommand(const lcm::ReceiveBuffer*, const std::string&, const airtube::esc_command_t* m) {
    commands.push_back(*m);
  }
  void onStatus(const lcm::ReceiveBuffer*, const std::string&,
                const airtube::controller_status_t* m) {
    statuses.push_back(*m);
  }
};

route::RouteDescription twoStops() {
  route::RouteDescription d;
  d.num_stops = 2;
  d.limits.cruise_altitude_m = 60;
  d.limits.cruise_speed_mps = 30;
  d.stop[1] = {2000, 0, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  return d;
}

airtube::vehicle_state_t stateAt(std::int64_t k, std::int64_t boot_id, double z = 0) {
  airtube::vehicle_state_t m{};
  m.utime = k * app::kControlPeriodUs;
  m.seq = k;
  m.boot_id = boot_id;
  m.position_m[2] = z;
  m.on_ground = z <= 0;
  return m;
}

struct Fixture {
  lcm::LCM lcm{"memq://"};
  Listener heard;
  hil::Channels ch{"NODE_TEST_"};
  hil::FlightComputerNode* node = nullptr;
  hil::SignedBus sim{lcm, &test::testKey(), link::SenderId::kSimulator};
  hil::SignedBus bridge{lcm, &test::testKey(), link::SenderId::kBridge};
  std::uint64_t now_us = 0;

  Fixture() {
    REQUIRE(lcm.good());
    g_core.powerOnReset();
    control::MpcConfig config;
    config.tube_radius_m = 10;
    REQUIRE(g_core.loadRoute(twoStops(), config, 2.0) == app::RouteLoad::kOk);
    lcm.subscribe(ch.escCommand(), &Listener::onCommand, &heard);
    lcm.subscribe(ch.controllerStatus(), &Listener::onStatus, &heard);
    node = new hil::FlightComputerNode(lcm, ch.prefix, g_core, &test::testRing());
  }
  ~Fixture() { delete node; }
  Fixture(const Fixture&) = delete;
  Fixture& operator=(const Fixture&) = delete;

  /// Delivers everything queued (the node's answers included), advancing the clock by dt_us.
  void spin(std::uint64_t dt_us = 1000) {
    now_us += dt_us;
    node->spinOnce(0, now_us);
    for (int i = 0; i < 10; ++i) {  // deliver what was published, the node's answers included
      if (node->spinOnce(0, now_us) <= 0) break;
    }
  }
  void sendState(const airtube::vehicle_state_t& m) {
    sim.publish(ch.state(), m);
    spin();
  }
};

}  // namespace

TEST_CASE("the LCM node answers states, repeats and refusals as the core says", "[node]") {
  Fixture f;
  const std::int64_t boot = 0x1234567890;
  for (int k = 0; k < 8; ++k) f.sendState(stateAt(k, boot));
  REQUIRE(f.heard.commands.size() == 8);
  CHECK(f.heard.commands.back().seq == 7);  // the step index: a lockstep bridge sees repeats
  CHECK(f.heard.commands.back().armed);     // 0.5 s of arming, then throttle
  CHECK(g_core.counters().steps == 8);
  // The simulator asks again: the same command, no second solve.
  f.sendState(stateAt(7, boot));
  REQUIRE(f.heard.commands.size() == 9);
  CHECK(f.heard.commands[8].dshot[0] == f.heard.commands[7].dshot[0]);
  CHECK(f.node->counters().repeats == 1);
  CHECK(g_core.counters().steps == 8);
  // Off the control grid, undecodable, and an hour ahead: dropped and counted, no answer.
  airtube::vehicle_state_t off = stateAt(8, boot);
  off.utime += 1;
  f.sendState(off);
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  f.lcm.publish(f.ch.state(), junk, sizeof junk);
  f.spin();
  f.sendState(stateAt(36000 + 8, boot));
  CHECK(f.heard.commands.size() == 9);
  CHECK(f.node->counters().off_grid == 1);
  CHECK(f.node->busCounters().decode_errors == 1);
  CHECK(g_core.intakeCounters().ahead == 1);
  CHECK(f.node->messagesDropped() == 3);
  // The next real state is flown.
  f.sendState(stateAt(8, boot));
  REQUIRE(f.heard.commands.size() == 10);
  CHECK(f.heard.commands.back().utime == 800000);
  CHECK(f.heard.statuses.back().states_refused == 1);
}

TEST_CASE("the LCM node recognises a restarted simulator by its boot id", "[node]") {
  Fixture f;
  // On the ground in the arming sequence: the core's own record of the ground (a simulator
  // that restarts in the air is refused: test_flight_core.cpp).
  for (int k = 0; k < 4; ++k) f.sendState(stateAt(k, 111));
  const std::size_t answered = f.heard.commands.size();
  // The new simulator's first state, asked for again by its retry, then its second: the third
  // state of the new run starts the flight again (arming first).
  f.sendState(stateAt(0, 222));
  f.sendState(stateAt(0, 222));
  CHECK(f.heard.commands.size() == answered);
  f.sendState(stateAt(1, 222));
  REQUIRE(f.heard.commands.size() == answered + 1);
  CHECK_FALSE(f.heard.commands.back().armed);
  CHECK(g_core.counters().restarts == 1);
  CHECK(f.heard.statuses.back().phase == static_cast<std::int8_t>(app::Phase::kFlying));
}

TEST_CASE("the LCM node keeps the failsafe on its own clock when states stop", "[node]") {
  Fixture f;
  for (int k = 0; k < 30; ++k) f.sendState(stateAt(k, 5));
  const std::size_t answered = f.heard.commands.size();
  const airtube::esc_command_t last = f.heard.commands.back();
  // 0.25 s of silence: the last command again every period (the ESCs' signal kept alive, as a
  // DShot driver does), unchanged; past 0.3 s: the open-loop descent, flagged as from the clock.
  f.spin(120000);
  f.spin(110000);
  REQUIRE(f.heard.commands.size() == answered + 2);
  for (std::size_t i = answered; i < answered + 2; ++i) {
    CHECK(f.heard.commands[i].seq == last.seq);
    for (int m = 0; m < 4; ++m) CHECK(f.heard.commands[i].dshot[m] == last.dshot[m]);
  }
  CHECK(f.node->counters().refreshes == 2);
  f.spin(80000);
  REQUIRE(f.heard.commands.size() == answered + 3);
  CHECK(f.heard.commands.back().seq == 29);  // for the last state: a lockstep bridge repeats
  const airtube::controller_status_t& s = f.heard.statuses.back();
  CHECK(s.from_tick);
  CHECK(s.failsafe);
  CHECK(s.rung == static_cast<std::int8_t>(app::Rung::kOpenLoopDescent));
  double sum = 0;
  for (double v : s.motor_force_cmd_n) sum += v;
  CHECK(sum < 800 * 9.81);  // the descent law on the dead reckoning: sinking, never falling
  CHECK(sum > (9.81 - 3.0) * 800 - 1.0);
  CHECK(f.node->counters().tick_commands == 1);
}

TEST_CASE("the LCM node re-arms one ESC from its telemetry, the others keep flying", "[node]") {
  Fixture f;
  std::int64_t k = 0;
  for (; k < 20; ++k) f.sendState(stateAt(k, 9, k * 0.5));
  REQUIRE(f.heard.commands.back().armed);
  for (int frame = 0; frame < 3; ++frame) {
    airtube::esc_telemetry_t t{};
    t.utime = f.heard.commands.back().utime;
    t.armed[0] = t.armed[1] = t.armed[3] = true;  // ESC 3 lost its arming
    f.bridge.publish(f.ch.escTelemetry(), t);
    f.spin();
    f.sendState(stateAt(k, 9, k * 0.5));
    ++k;
  }
  CHECK(g_core.counters().rearms == 1);
  const airtube::esc_command_t& c = f.heard.commands.back();
  CHECK_FALSE(c.armed);
  esc::DshotFrame d;
  REQUIRE(esc::decodeDshot(static_cast<std::uint16_t>(c.dshot[2]), d));
  CHECK(d.kind == esc::DshotKind::kStop);
  REQUIRE(esc::decodeDshot(static_cast<std::uint16_t>(c.dshot[0]), d));
  CHECK(d.kind == esc::DshotKind::kThrottle);
}
