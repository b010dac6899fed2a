// libFuzzer target: every airtube LCM message type through the receivers' decode-and-handle
// path. The input's first byte picks a channel, the rest is published on it (memq://); the
// flight computer's node (no route loaded), the ESC bridge's node and the simulator's node
// handle it as they would in an insecure run (so that what the bytes say reaches the handlers:
// the fuzzer cannot sign), the flight recorder writes it (to /dev/null) and counts it towards its
// steps, and a signed receiver of each type checks it too and must refuse it.
// Whatever the bytes, nothing may crash, and no forged message may pass the signed receivers.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/esc_bridge_node.hpp"
#include "airtube/hil/fc_node.hpp"
#include "airtube/hil/flight_recorder.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/hil/sim_node.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"

using namespace airtube;

namespace {

const link::SigningKey& fuzzKey() {
  static const link::SigningKey key = [] {
    link::SigningKey k;
    std::uint8_t bytes[link::kKeyBytes] = {1, 2, 3};
    k.set(bytes);
    return k;
  }();
  return key;
}

/// The signed receivers: each message type decoded and checked as the secure nodes do.
struct SignedReceivers {
  hil::SignedBus* bus = nullptr;
  hil::Channels ch;
  template <typename Msg>
  void check(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    Msg m;
    if (bus->receive(rbuf, channel, hil::allowedSender(ch, channel), m)) std::abort();
  }
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (channel == ch.state()) check<airtube::vehicle_state_t>(rbuf, channel);
    if (channel == ch.escCommand()) check<airtube::esc_command_t>(rbuf, channel);
    if (channel == ch.motorForces()) check<airtube::motor_forces_t>(rbuf, channel);
    if (channel == ch.escTelemetry()) check<airtube::esc_telemetry_t>(rbuf, channel);
    if (channel == ch.controllerStatus()) check<airtube::controller_status_t>(rbuf, channel);
    if (channel.find("HEARTBEAT_") != std::string::npos || channel == ch.recorderAck()) {
      check<airtube::heartbeat_t>(rbuf, channel);
    }
  }
};

struct World {
  lcm::LCM lcm{"memq://"};
  hil::Channels ch{"FUZZ_"};
  app::FlightCore<double> core;
  hil::FlightComputerNode* fc = nullptr;
  hil::EscBridgeNode* bridge = nullptr;
  hil::SimulatorNode* simulator = nullptr;
  hil::FlightRecorder* recorder = nullptr;
  hil::SignedBus secure{lcm, &fuzzKey(), link::SenderId::kTool};
  SignedReceivers receivers;
  World() {
    if (!lcm.good()) std::abort();
    fc = new hil::FlightComputerNode(lcm, ch.prefix, core, nullptr);
    hil::BridgeOptions bo;
    bo.prefix = ch.prefix;
    bo.quiet = true;
    bridge = new hil::EscBridgeNode(lcm, bo, nullptr);
    hil::SimOptions so;
    so.prefix = ch.prefix;
    so.quiet = true;
    so.wait_for_recorder = true;  // its handler of the recorder's acknowledgements too
    simulator = new hil::SimulatorNode(lcm, so, sim::Params{}, nullptr);
    hil::RecorderOptions ro;
    ro.prefix = ch.prefix;
    ro.log_path = "/dev/null";
    recorder = new hil::FlightRecorder(lcm, ro, nullptr);
    if (!recorder->open()) std::abort();
    receivers.bus = &secure;
    receivers.ch = ch;
    lcm.subscribe(ch.prefix + ".*", &SignedReceivers::on, &receivers);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static World* w = new World();
  if (size == 0) return 0;
  const std::string channels[] = {
      w->ch.state(),         w->ch.escCommand(),       w->ch.motorForces(),
      w->ch.escTelemetry(),  w->ch.controllerStatus(), w->ch.heartbeat("SIM"),
      w->ch.heartbeat("FC"), w->ch.heartbeat("HIL"),   w->ch.recorderAck()};
  w->lcm.publish(channels[data[0] % 9], data + 1, static_cast<unsigned>(size - 1));
  // Deliver it and everything the handlers published in answer (bounded).
  for (int i = 0; i < 64 && w->lcm.handleTimeout(0) > 0; ++i) {
  }
  static std::uint64_t now_us = 0;
  now_us += 1000;
  w->fc->spinOnce(0, now_us);
  return 0;
}
