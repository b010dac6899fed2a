#pragma once
/// @file
/// The flight computer's LCM node: a thin transport around the firmware's FlightCore. States
/// in (AIRTUBE_STATE) become core calls, the core's commands go out as ESC_COMMAND and
/// CONTROLLER_STATUS, ESC telemetry goes to the core, and the core's own clock is ticked from
/// the node's loop (the failsafe when states stop). All flight behaviour is in the core; this
/// file only translates (lcm_translate.hpp) and keeps the heartbeat. A library, so that its
/// restart, repeat, stale and re-arm handling is tested in one process over memq://.
///
/// As a flight computer's DShot driver does, the node keeps the ESCs' signal alive: with no
/// new command for a control period it sends the last one again, unchanged (its sequence
/// number too, so a lockstep bridge takes it as a retry). Without it, a state source that
/// stops would let the ESCs cut on signal loss (0.25 s) before the core's ladder (0.3 s).

#include <chrono>
#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <utility>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"

namespace airtube::hil {

struct FcNodeCounters {
  std::int64_t off_grid = 0;  ///< states whose time is not on the control grid
  std::int64_t answers = 0, repeats = 0, tick_commands = 0, sim_restarts_seen = 0;
  std::int64_t refreshes = 0;  ///< the last command sent again to keep the ESCs' signal
};

class FlightComputerNode {
 public:
  /// `key` null: an explicit insecure run (nothing signed or checked). `computer`: which of a
  /// hot standby's two it is (its sender id and its channels); A when it is the only one.
  FlightComputerNode(lcm::LCM& lcm, const std::string& prefix, app::FlightCore<double>& core,
                     const KeyRing* keys, Computer computer = Computer::kA);

  /// Handles LCM traffic for at most wait_ms, then runs the core's clock at now_us (a
  /// monotonic clock of the caller's). Returns the number of messages handled, -1 on error.
  int spinOnce(int wait_ms, std::uint64_t now_us);
  /// Publishes the heartbeat (running, or finished once the core is disarmed after flying),
  /// and with it the mission, when one was set.
  void heartbeat();
  /// The process's loop: spins (the core's clock at ten times the control rate), a heartbeat a
  /// second, until the simulator is done. 0, or 3 on an LCM error or when nothing arrived for
  /// idle_timeout_s (said on stderr, naming `url`).
  [[nodiscard]] int run(double idle_timeout_s, const std::string& url);
  /// The flight computer's account: the core's outcome and counters, then the links'.
  [[nodiscard]] std::string summary() const;

  /// The mission this computer flies (its program's record of it): sent with every heartbeat,
  /// so that the flight record holds it.
  void setMission(const airtube::mission_t& mission);

  [[nodiscard]] bool simulatorDone() const { return sim_done_; }
  const FcNodeCounters& counters() const { return counters_; }
  std::int64_t messagesDropped() const;
  const app::FlightCore<double>& core() const { return core_; }
  const BusCounters& busCounters() const { return bus_.counters(); }
  const SignedBus& bus() const { return bus_; }
  std::int64_t bootId() const { return boot_id_; }
  Computer computer() const { return computer_; }

  /// Called with each state's time before the core gets it; false: the state is not heard.
  /// Fault injection: airtube-fc's --die-at and --reset-at end the process there, as a
  /// computer that dies or resets mid-step, and a computer still booting hears nothing.
  void setBeforeState(std::function<bool(std::int64_t state_utime)> hook) {
    before_state_ = std::move(hook);
  }
  /// Fault injection: from this simulated time, motor 1's command is this much higher (N): a
  /// computer that computes wrongly (airtube-fc --command-bias).
  void setCommandBias(double from_s, double bias_n) {
    command_bias_from_s_ = from_s;
    command_bias_n_ = bias_n;
  }

 private:
  std::function<bool(std::int64_t state_utime)> before_state_;
  double command_bias_from_s_ = -1, command_bias_n_ = 0;
  void onState(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onTelemetry(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onSimHeartbeat(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  /// The bridge's forces: a hot standby's ladder verdict reaches the core through them.
  void onForces(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publish(const app::CoreCommand& c, double solve_us);
  /// The last command again when none went out for a period (see above).
  void refreshCommand(std::uint64_t now_us);

  lcm::LCM& lcm_;
  Computer computer_;
  SignedBus bus_;
  app::FlightCore<double>& core_;
  Channels ch_;
  std::uint64_t now_us_ = 0;
  std::int64_t status_seq_ = 0, heartbeat_seq_ = 0, boot_id_ = 0, sim_boot_id_ = 0;
  std::int64_t last_utime_ = 0;
  bool sim_done_ = false;
  bool ladder_heard_ = false;
  airtube::esc_command_t last_command_{};
  bool have_command_ = false;
  std::uint64_t last_command_us_ = 0;  ///< the caller's clock at the last command sent
  FcNodeCounters counters_;
  std::unique_ptr<airtube::mission_t> mission_;  ///< on the heap: 8 KiB of route text
};

}  // namespace airtube::hil
