// The ESC bridge's LCM node in one process over memq://: arming, a repeated command answered
// without advancing the ESCs, older commands dropped (and the re-anchoring that keeps a stray
// newer one from locking the bridge out), the ESCs reset on a simulator restart, and in real
// time the signal-loss cut on the bridge's own clock (stepped by the test).
#include <catch2/catch.hpp>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/hil/esc_bridge_node.hpp"
#include "test_key.hpp"
#include "test_key_ring.hpp"

using namespace airtube;

namespace {

struct Heard {
  std::vector<airtube::motor_forces_t> forces;
  void on(const lcm::ReceiveBuffer*, const std::string&, const airtube::motor_forces_t* m) {
    forces.push_back(*m);
  }
};

struct Fixture {
  lcm::LCM lcm{"memq://"};
  hil::Channels ch{"BRIDGE_TEST_"};
  Heard heard;
  hil::BridgeOptions options;
  hil::EscBridgeNode* node = nullptr;
  hil::SignedBus fc{lcm, &test::testKey(), link::SenderId::kFlightComputer};
  hil::SignedBus sim{lcm, &test::testKey(), link::SenderId::kSimulator};
  /// `wall_clock_s`: a clock of the test's own, and the bridge in real time on it.
  explicit Fixture(double (*wall_clock_s)() = nullptr) {
    REQUIRE(lcm.good());
    options.prefix = ch.prefix;
    options.quiet = true;
    if (wall_clock_s != nullptr) {
      options.realtime = true;
      options.wall_clock_s = wall_clock_s;
    }
    lcm.subscribe(ch.motorForces(), &Heard::on, &heard);
    node = new hil::EscBridgeNode(lcm, options, &test::testRing());
  }
  ~Fixture() { delete node; }
  Fixture(const Fixture&) = delete;
  Fixture& operator=(const Fixture&) = delete;
  void spin() {
    for (int i = 0; i < 10; ++i) {
      if (node->spinOnce(0) <= 0) break;
    }
  }
  /// A command for step k: all four ESCs at `value` (0: stop, 48..2047: throttle).
  void command(std::int64_t k, std::uint16_t value) {
    airtube::esc_command_t c{};
    c.utime = k * 100000;
    c.state_utime = c.utime;
    c.seq = k;
    for (int i = 0; i < 4; ++i)
      c.dshot[i] = static_cast<std::int16_t>(esc::encodeDshot(value, false));
    c.armed = value >= esc::kDshotMinThrottle;
    fc.publish(ch.escCommand(), c);
    spin();
  }
};

}  // namespace

TEST_CASE("the bridge arms, answers repeats without advancing, drops older commands", "[bridge]") {
  Fixture f;
  // Throttle before arming: ignored. Then 0.3 s of stops arm the ESCs.
  f.command(0, 1000);
  REQUIRE(f.heard.forces.size() == 1);
  CHECK(f.heard.forces[0].force_n[0] == 0.0);
  CHECK(f.node->escs().esc(0).counters().throttle_disarmed == 1);
  for (int k = 1; k <= 4; ++k) f.command(k, 0);
  CHECK(f.node->escs().esc(0).armed());
  f.command(5, 1500);
  f.command(6, 1500);
  REQUIRE(f.heard.forces.size() == 7);
  const double spun_up = f.heard.forces[6].force_n[0];
  CHECK(spun_up > f.heard.forces[5].force_n[0]);  // the first-order lag
  // The same command again (a retry): the same forces, the motors not advanced.
  f.command(6, 1500);
  REQUIRE(f.heard.forces.size() == 8);
  CHECK(f.heard.forces[7].force_n[0] == spun_up);
  CHECK(f.heard.forces[7].utime == 600000);
  // An older command: dropped and counted, no answer.
  f.command(3, 1500);
  CHECK(f.heard.forces.size() == 8);
  CHECK(f.node->staleCommands() == 1);
  // Three older commands that agree (a new run that the bridge has not been told of): the
  // sequence re-anchors on the third instead of refusing for ever.
  f.command(3, 1500);
  f.command(4, 1500);
  CHECK(f.heard.forces.size() == 9);
  CHECK(f.node->commandResyncs() == 1);
}

TEST_CASE("the bridge resets its ESCs when the simulator restarts", "[bridge]") {
  Fixture f;
  for (int k = 0; k < 4; ++k) f.command(k, 0);
  REQUIRE(f.node->escs().esc(2).armed());
  auto beat = [&](std::int64_t boot) {
    airtube::heartbeat_t hb{};
    hb.boot_id = boot;
    hb.state = static_cast<std::int8_t>(hil::ProcessState::kRunning);
    f.sim.publish(f.ch.heartbeat("SIM"), hb);
    f.spin();
  };
  beat(1);
  beat(1);
  CHECK(f.node->simulatorRestarts() == 0);
  beat(2);  // a new boot id: a new flight, with ESCs that are off
  CHECK(f.node->simulatorRestarts() == 1);
  CHECK_FALSE(f.node->escs().esc(2).armed());
  // The new run's first command (step 0) is taken although the last one was step 3.
  f.command(0, 0);
  CHECK(f.heard.forces.back().utime == 0);
}

namespace {
// The bridge's wall clock in the real-time test: stepped by the test, not by the machine.
double g_fake_wall_s = 1000.0;
double fakeWallS() {
  return g_fake_wall_s;
}
}  // namespace

TEST_CASE(
    "real time: commands stopped, the bridge's own clock cuts every motor 250 ms after "
    "its last valid frame, not before",
    "[bridge][realtime]") {
  g_fake_wall_s = 1000.0;
  Fixture fixture(&fakeWallS);
  hil::EscBridgeNode& node = *fixture.node;
  const Heard& heard = fixture.heard;
  auto command = [&](std::int64_t k, std::uint16_t value) { fixture.command(k, value); };
  // Armed by 0.4 s of stops, then flying at throttle 1500, a command every 0.1 s.
  std::int64_t k = 0;
  for (; k < 5; ++k, g_fake_wall_s += 0.1) command(k, 0);
  for (; k < 12; ++k, g_fake_wall_s += 0.1) command(k, 1500);
  const double last_frame_s = g_fake_wall_s - 0.1;
  REQUIRE(node.escs().esc(0).armed());
  REQUIRE(heard.forces.back().force_n[0] > 0);
  // No command from here on: the clock runs in 10 ms ticks and the forces go out each period.
  double cut_at_s = -1;
  for (; g_fake_wall_s < last_frame_s + 1.0; g_fake_wall_s += 0.01) {
    const std::size_t before = heard.forces.size();
    node.spinOnce(0);
    for (std::size_t i = before; i < heard.forces.size(); ++i) {
      const airtube::motor_forces_t& f = heard.forces[i];
      const bool all_cut = f.force_n[0] == 0 && f.force_n[1] == 0 && f.force_n[2] == 0 &&
                           f.force_n[3] == 0 && !f.motor_running[0] && !f.motor_running[3];
      if (cut_at_s < 0 && all_cut) cut_at_s = g_fake_wall_s;
      // Before the timeout the motors still run on their last frames.
      if (g_fake_wall_s < last_frame_s + 0.25 - 1e-9) CHECK(f.force_n[0] > 0);
    }
  }
  INFO("cut " << cut_at_s - last_frame_s << " s after the last valid frame");
  REQUIRE(cut_at_s > 0);
  CHECK(cut_at_s - last_frame_s >= 0.25 - 1e-9);
  CHECK(cut_at_s - last_frame_s <= 0.25 + fixture.options.period_s + 0.01 + 1e-9);
  for (int i = 0; i < 4; ++i) CHECK(node.escs().esc(i).counters().signal_loss_cuts == 1);
}

TEST_CASE("a hot standby: a step waits for both computers, then its period ends without one",
          "[bridge][standby]") {
  lcm::LCM lcm{"memq://"};
  REQUIRE(lcm.good());
  const hil::Channels ch{"STANDBY_TEST_"};
  Heard heard;
  lcm.subscribe(ch.motorForces(), &Heard::on, &heard);
  hil::BridgeOptions options;
  options.prefix = ch.prefix;
  options.quiet = true;
  options.standby = true;
  options.step_wait_s = 0.05;
  hil::EscBridgeNode node(lcm, options, &test::testRing());
  hil::SignedBus a{lcm, &test::testKey(), link::SenderId::kFlightComputer};
  hil::SignedBus b{lcm, &test::testKey(), link::SenderId::kStandbyComputer};
  hil::SignedBus sim{lcm, &test::testKey(), link::SenderId::kSimulator};
  auto spin = [&] {
    for (int i = 0; i < 10; ++i) {
      if (node.spinOnce(0) <= 0) break;
    }
  };
  auto send = [&](hil::SignedBus& bus, hil::Computer c, std::int64_t k) {
    airtube::esc_command_t m{};
    m.utime = m.state_utime = k * 100000;
    m.seq = k;
    for (auto& w : m.dshot) w = static_cast<std::int16_t>(esc::encodeDshot(0, false));
    bus.publish(ch.escCommand(c), m);
    spin();
  };
  auto state = [&](std::int64_t k) {
    airtube::vehicle_state_t s{};
    s.utime = k * 100000;
    sim.publish(ch.state(), s);
    spin();
  };
  auto waitPast = [&](double s) {
    const double until = hil::wallS() + s;
    while (hil::wallS() < until) node.spinOnce(5);
  };
  // Both answer: each step is decided as soon as the second is in, for A.
  for (std::int64_t k = 0; k < 3; ++k) {
    state(k);
    send(a, hil::Computer::kA, k);
    CHECK(heard.forces.size() == static_cast<std::size_t>(k));  // B still to come
    send(b, hil::Computer::kB, k);
    REQUIRE(heard.forces.size() == static_cast<std::size_t>(k + 1));
    CHECK(heard.forces.back().commander == 0);
  }
  // A falls silent at step 3: the step waits its period for A, then B commands it.
  state(3);
  send(b, hil::Computer::kB, 3);
  CHECK(heard.forces.size() == 3);
  waitPast(0.1);
  REQUIRE(heard.forces.size() == 4);
  CHECK(heard.forces.back().commander == 1);
  CHECK(heard.forces.back().switch_reason == 1);  // A's command was missing
  CHECK(node.missedAnswers(hil::Computer::kA) == 1);
  // A is no longer waited for: B's answer decides the next step at once.
  state(4);
  send(b, hil::Computer::kB, 4);
  REQUIRE(heard.forces.size() == 5);
  CHECK(heard.forces.back().commander == 1);
  CHECK(heard.forces.back().switch_reason == 0);
  // Neither answers step 5: its period ends with the ESCs running on, and the forces say so.
  state(5);
  CHECK(heard.forces.size() == 5);
  waitPast(0.1);
  REQUIRE(heard.forces.size() == 6);
  CHECK(heard.forces.back().commander == -1);
  CHECK(heard.forces.back().command_seq == -1);
  CHECK(node.stepsWithoutCommand() == 1);
  // A command for a step already decided (a replay, or a late answer) is no new decision.
  send(b, hil::Computer::kB, 4);
  CHECK(heard.forces.size() == 6);
}
