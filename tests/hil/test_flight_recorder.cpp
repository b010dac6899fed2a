// The flight recorder in one process over memq://: a step is acknowledged only once the record
// holds its state, the simulator's truth, ESC command, controller status and motor forces; a forged
// message is written but never completes a step; a repeated state is acknowledged again (the
// acknowledgement may have been lost); a simulator restart starts the steps again; and the log it
// writes holds every message it heard, readable by LCM's own log reader.
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <thread>
#include <vector>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/hil/flight_recorder.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "test_key.hpp"

using namespace airtube;

namespace {

struct Acks {
  std::vector<std::int64_t> utimes;
  void on(const lcm::ReceiveBuffer*, const std::string&, const airtube::heartbeat_t* m) {
    utimes.push_back(m->utime);
  }
};

struct Fixture {
  lcm::LCM lcm{"memq://"};
  hil::Channels ch{"REC_TEST_"};
  hil::RecorderOptions options;
  Acks acks;
  hil::SignedBus sim{lcm, &test::testKey(), link::SenderId::kSimulator};
  hil::SignedBus fc{lcm, &test::testKey(), link::SenderId::kFlightComputer};
  hil::SignedBus bridge{lcm, &test::testKey(), link::SenderId::kBridge};
  hil::SignedBus rogue{lcm, &test::otherKey(), link::SenderId::kBridge};
  std::unique_ptr<hil::FlightRecorder> recorder;
  std::int64_t boot_id = 1234;

  explicit Fixture(const std::string& name) {
    REQUIRE(lcm.good());
    options.prefix = ch.prefix;
    options.log_path = std::string(AIRTUBE_TEST_OUTPUT_DIR) + "/" + name + ".lcmlog";
    options.quiet = true;
    lcm.subscribe(ch.recorderAck(), &Acks::on, &acks);
    recorder = std::make_unique<hil::FlightRecorder>(lcm, options, &test::testKey());
    REQUIRE(recorder->open());
    spin();
  }
  void spin() {
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  void state(std::int64_t k) {
    airtube::vehicle_state_t m{};
    m.utime = k * 100000;
    m.seq = k;
    m.boot_id = boot_id;
    sim.publish(ch.state(), m);
    spin();
  }
  void truth(std::int64_t k) {
    airtube::truth_t m{};
    m.utime = k * 100000;
    m.seq = k;
    sim.publish(ch.truth(), m);
    spin();
  }
  void command(std::int64_t k) {
    airtube::esc_command_t m{};
    m.utime = m.state_utime = k * 100000;
    m.seq = k;
    fc.publish(ch.escCommand(), m);
    spin();
  }
  void status(std::int64_t k) {
    airtube::controller_status_t m{};
    m.utime = m.state_utime = k * 100000;
    m.seq = k;
    fc.publish(ch.controllerStatus(), m);
    spin();
  }
  void forces(std::int64_t k, hil::SignedBus& from) {
    airtube::motor_forces_t m{};
    m.utime = k * 100000;
    m.seq = k;
    from.publish(ch.motorForces(), m);
    spin();
  }
  void step(std::int64_t k) {
    state(k);
    truth(k);
    command(k);
    status(k);
    forces(k, bridge);
  }
};

}  // namespace

TEST_CASE("a step is acknowledged once, when all five of its messages are held", "[recorder]") {
  Fixture f("complete_steps");
  f.state(0);
  f.command(0);
  f.status(0);
  CHECK(f.acks.utimes.empty());
  CHECK(f.recorder->lastStepUtime() == -1);
  f.forces(0, f.bridge);
  CHECK(f.acks.utimes.empty());  // the truth is part of the record too
  f.truth(0);
  REQUIRE(f.acks.utimes == std::vector<std::int64_t>{0});
  CHECK(f.recorder->lastStepUtime() == 0);
  // Any order within the step: the forces before the status.
  f.state(1);
  f.truth(1);
  f.forces(1, f.bridge);
  f.command(1);
  CHECK(f.acks.utimes.size() == 1);
  f.status(1);
  CHECK(f.acks.utimes == std::vector<std::int64_t>{0, 100000});
  CHECK(f.recorder->counters().steps_acknowledged == 2);
}

TEST_CASE("a forged message is recorded but never completes a step", "[recorder]") {
  Fixture f("forged");
  f.state(0);
  f.truth(0);
  f.command(0);
  f.status(0);
  f.forces(0, f.rogue);  // signed with another key
  CHECK(f.acks.utimes.empty());
  CHECK(f.recorder->counters().not_counted == 1);
  f.forces(0, f.bridge);
  CHECK(f.acks.utimes == std::vector<std::int64_t>{0});
  const std::int64_t events = f.recorder->counters().events;
  f.recorder->close();
  // The log holds every message heard, the forged one included, in LCM's own format.
  lcm::LogFile log(f.options.log_path, "r");
  REQUIRE(log.good());
  std::int64_t read = 0, forces_read = 0;
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
    ++read;
    if (ev->channel == f.ch.motorForces()) ++forces_read;
  }
  CHECK(read >= events);  // and the closing heartbeat
  CHECK(forces_read == 2);
}

TEST_CASE("a repeated state is acknowledged again, and a restart begins the steps again",
          "[recorder]") {
  Fixture f("repeats");
  f.step(0);
  f.step(1);
  REQUIRE(f.acks.utimes.size() == 2);
  f.state(1);  // the simulator asks again: our acknowledgement was lost
  CHECK(f.acks.utimes.size() == 3);
  CHECK(f.acks.utimes.back() == 100000);
  f.forces(1, f.bridge);  // the repeated answers change nothing
  CHECK(f.acks.utimes.size() == 3);
  CHECK(f.recorder->counters().steps_acknowledged == 2);
  // A new simulator run: its first state twice is no restart yet (one odd state, or another
  // run's beside the real ones, must not begin the steps again); the third makes it one, and
  // step 0 is acknowledged again.
  f.boot_id = 99;
  f.state(0);
  f.state(0);
  CHECK(f.recorder->counters().other_run_states == 2);
  f.step(0);
  CHECK(f.acks.utimes.size() == 4);
  CHECK(f.acks.utimes.back() == 0);
  // One state of the old run in between: the new run is the recorder's now, and the old one's
  // state counts for no step.
  f.boot_id = 1234;
  f.state(2);
  CHECK(f.recorder->counters().other_run_states == 3);
  CHECK(f.acks.utimes.size() == 4);
}

TEST_CASE("a log that cannot be written is refused at open", "[recorder]") {
  lcm::LCM lcm("memq://");
  hil::RecorderOptions o;
  o.log_path = "/nonexistent-dir/flight.lcmlog";
  hil::FlightRecorder recorder(lcm, o, &test::testKey());
  CHECK_FALSE(recorder.open());
}

TEST_CASE("a flood grows the log by the evidence budget a step at most, and drain ends",
          "[recorder][flood]") {
  Fixture f("flood");
  hil::SignedBus unsigned_bus{f.lcm, nullptr, link::SenderId::kTool};
  const int steps = 20, flood_per_step = 500;
  for (int k = 0; k < steps; ++k) {
    f.step(k);
    airtube::vehicle_state_t m{};
    for (int i = 0; i < flood_per_step; ++i) {
      m.utime = k * 100000 + 1 + i;
      unsigned_bus.publish(f.ch.state(), m);
      f.rogue.publish(f.ch.state(), m);
    }
    f.spin();
  }
  const hil::RecorderCounters& c = f.recorder->counters();
  CHECK(f.acks.utimes.size() == static_cast<std::size_t>(steps));
  CHECK(c.evidence_written + c.evidence_not_written == 2 * steps * flood_per_step);
  CHECK(c.evidence_not_written > 0);
  // The vehicle's 5 messages a step and the recorder's own acknowledgement (and a heartbeat or
  // two), and the evidence within its budget.
  const std::int64_t state_bytes = airtube::vehicle_state_t{}.getEncodedSize();
  CHECK(c.evidence_written * state_bytes <= (steps + 1) * f.options.evidence_bytes_per_step);
  CHECK(c.events - c.evidence_written >= 6 * steps);
  CHECK(c.events - c.evidence_written <= 6 * steps + 3);
  // drain() ends while the flood goes on, within its limit.
  std::atomic<bool> stop{false};
  std::thread flooder([&] {
    airtube::vehicle_state_t m{};
    while (!stop) unsigned_bus.publish(f.ch.state(), m);
  });
  const auto t0 = std::chrono::steady_clock::now();
  f.recorder->drain(10, 300);
  const double drain_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stop = true;
  flooder.join();
  CHECK(drain_s < 1.0);
}
