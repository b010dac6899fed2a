// The simulator's LCM node in one process over memq://, with the flight computer and the
// bridge played by this test inside the LCM callbacks: lockstep states one period apart with
// the run id, a lost answer asked for again, refused forces (NaN, out of range, an old step),
// and the end when the flight computer says it has finished.
#include <catch2/catch.hpp>
#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "airtube/hil/sim_node.hpp"
#include "test_key.hpp"
#include "test_key_ring.hpp"

using namespace airtube;

namespace {

/// Answers every state with hover forces, except as told; says "finished" at a given step.
struct Peers {
  lcm::LCM* lcm = nullptr;
  hil::SignedBus* fc = nullptr;      ///< speaks as the flight computer
  hil::SignedBus* bridge = nullptr;  ///< speaks as the ESC bridge
  hil::Channels ch{"SIM_TEST_"};
  std::vector<airtube::vehicle_state_t> states;
  std::int64_t finish_at_utime = 1000000;
  std::int64_t drop_once_at = -1;  ///< this step's first state goes unanswered
  bool bad_first = false;          ///< before each good answer: NaN, too large, an old step
  std::int64_t seq = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&, const airtube::vehicle_state_t* m) {
    states.push_back(*m);
    if (m->utime == drop_once_at * 100000) {
      drop_once_at = -1;
      return;
    }
    if (m->utime >= finish_at_utime) {
      // Before the forces, as the flight computer does: the simulator hears it first.
      hil::publishHeartbeat(*fc, ch.heartbeat("FC"), hil::Process::kFlightComputer,
                            hil::ProcessState::kFinished, m->utime, seq, 1);
    }
    airtube::motor_forces_t f{};
    f.utime = m->utime;
    if (bad_first) {
      f.force_n[0] = NAN;
      f.seq = seq++;
      bridge->publish(ch.motorForces(), f);
      f.force_n[0] = 20000;
      f.seq = seq++;
      bridge->publish(ch.motorForces(), f);
      f.force_n[0] = 0;
      f.utime = m->utime - 100000;  // an old step: ignored, not counted
      f.seq = seq++;
      bridge->publish(ch.motorForces(), f);
      f.utime = m->utime;
    }
    for (double& v : f.force_n) v = 800 * 9.81 / 4;
    f.seq = seq++;
    bridge->publish(ch.motorForces(), f);
  }
};

int flyWith(Peers& peers, hil::SimulatorNode*& out_node, lcm::LCM& lcm) {
  hil::SimOptions o;
  o.prefix = peers.ch.prefix;
  o.retry_ms = 5;
  o.step_timeout_s = 2;
  o.start_timeout_s = 2;
  o.quiet = true;
  static hil::SimulatorNode* node = nullptr;
  delete node;
  node = new hil::SimulatorNode(lcm, o, sim::Params{}, &test::testRing());
  out_node = node;
  // Both peers are there: their heartbeats are queued before the node starts.
  std::int64_t seq = 0;
  hil::publishHeartbeat(*peers.fc, peers.ch.heartbeat("FC"), hil::Process::kFlightComputer,
                        hil::ProcessState::kRunning, 0, seq, 1);
  hil::publishHeartbeat(*peers.bridge, peers.ch.heartbeat("HIL"), hil::Process::kBridge,
                        hil::ProcessState::kRunning, 0, seq, 2);
  return node->run();
}

}  // namespace

TEST_CASE("the simulator steps in lockstep and asks again for a lost answer", "[simnode]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Peers peers;
  peers.lcm = &lcm;
  hil::SignedBus fc_bus(lcm, &test::testKey(), link::SenderId::kFlightComputer);
  hil::SignedBus bridge_bus(lcm, &test::testKey(), link::SenderId::kBridge);
  peers.fc = &fc_bus;
  peers.bridge = &bridge_bus;
  peers.drop_once_at = 3;
  lcm.subscribe(peers.ch.state(), &Peers::on, &peers);
  hil::SimulatorNode* node = nullptr;
  CHECK(flyWith(peers, node, lcm) == 0);
  // Steps 0..10 (1 s), step 3 twice (its first answer was lost).
  REQUIRE(peers.states.size() == 12);
  CHECK(node->retries() == 1);
  CHECK(peers.states[3].utime == peers.states[4].utime);
  for (std::size_t i = 1; i < peers.states.size(); ++i) {
    CHECK(peers.states[i].boot_id == peers.states[0].boot_id);
    CHECK(peers.states[i].seq == peers.states[i - 1].seq + 1);
  }
  CHECK(peers.states.back().utime == 1000000);
  // Hover forces from rest on the ground: it stays there.
  CHECK(peers.states.back().position_m[2] == 0.0);
}

TEST_CASE("the simulator refuses NaN and out-of-range forces and ignores old answers",
          "[simnode]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Peers peers;
  peers.lcm = &lcm;
  hil::SignedBus fc_bus(lcm, &test::testKey(), link::SenderId::kFlightComputer);
  hil::SignedBus bridge_bus(lcm, &test::testKey(), link::SenderId::kBridge);
  peers.fc = &fc_bus;
  peers.bridge = &bridge_bus;
  peers.bad_first = true;
  peers.finish_at_utime = 300000;
  lcm.subscribe(peers.ch.state(), &Peers::on, &peers);
  hil::SimulatorNode* node = nullptr;
  CHECK(flyWith(peers, node, lcm) == 0);
  CHECK(peers.states.size() == 4);
  // NaN and 20 kN refused at steps 0..2; the old step's answer ignored; at step 3 the flight
  // computer's end is heard first.
  CHECK(node->dropped() == 2 * 3);
  CHECK(node->retries() == 0);
  CHECK(std::isfinite(node->plant().state()(2)));
}
