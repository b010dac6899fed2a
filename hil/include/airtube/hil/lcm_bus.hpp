#pragma once
/// @file
/// What the three LCM programs share: channel names (with a configurable prefix, so several
/// vehicles can share one network), the default URL, checked decoding, and time conventions.

#include <chrono>
#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "airtube/heartbeat_t.hpp"

namespace airtube::hil {

/// UDP multicast on loopback with ttl = 0: nothing leaves the machine.
inline const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
inline const char* kDefaultPrefix = "AIRTUBE_";

/// The two flight computers of a hot standby: A commands first, B is the standby. A alone is
/// the vehicle's only computer.
enum class Computer : std::uint8_t { kA = 0, kB = 1 };

/// Channel names: PREFIX + the name. docs/lcm.md "Messages" lists who publishes what. What a
/// flight computer publishes has a channel per computer: A's plain, B's with the suffix _B.
struct Channels {
  std::string prefix = kDefaultPrefix;
  std::string state() const { return prefix + "STATE"; }     // sim -> fc
  std::string truth() const { return prefix + "TRUTH"; }     // sim -> log
  std::string escCommand(Computer c = Computer::kA) const {  // fc -> bridge
    return prefix + "ESC_COMMAND" + suffix(c);
  }
  std::string motorForces() const { return prefix + "MOTOR_FORCES"; }    // bridge -> sim
  std::string escTelemetry() const { return prefix + "ESC_TELEMETRY"; }  // bridge -> fc
  std::string controllerStatus(Computer c = Computer::kA) const {        // fc -> log
    return prefix + "CONTROLLER_STATUS" + suffix(c);
  }
  std::string recorderAck() const { return prefix + "RECORDER_ACK"; }      // recorder -> sim
  std::string routeHandover() const { return prefix + "ROUTE_HANDOVER"; }  // bridge -> fc
  std::string mission(Computer c = Computer::kA) const {                   // fc -> log
    return prefix + "MISSION" + suffix(c);
  }
  /// A flight computer's heartbeat (HEARTBEAT_FC, HEARTBEAT_FC_B).
  std::string fcHeartbeat(Computer c = Computer::kA) const { return heartbeat("FC" + suffix(c)); }
  static std::string suffix(Computer c) { return c == Computer::kB ? "_B" : ""; }
  std::string world(const std::string& process) const {
    return prefix + "WORLD_" + process;  // SIM, HIL: each one's part of the world -> log
  }
  std::string heartbeat(const std::string& process) const {
    return prefix + "HEARTBEAT_" + process;  // SIM, FC, HIL, REC
  }
};

enum class Process : std::int8_t { kSim = 1, kFlightComputer = 2, kBridge = 3, kRecorder = 5 };
enum class ProcessState : std::int8_t { kStarting = 0, kRunning = 1, kFinished = 2, kFailed = 3 };

/// Decodes a received buffer into msg; false for a truncated message, a message of another type
/// (the fingerprint differs) or trailing bytes. Never aborts: only fixed-size arrays are used.
template <typename Msg>
[[nodiscard]] bool decodeChecked(const lcm::ReceiveBuffer* rbuf, Msg& msg) {
  if (rbuf == nullptr || rbuf->data == nullptr || rbuf->data_size > 1u << 20) return false;
  const int size = static_cast<int>(rbuf->data_size);
  return msg.decode(rbuf->data, 0, size) == size;
}

/// Simulated time: integer microseconds on the wire; step k of period T is at k T exactly.
inline std::int64_t stepUtime(std::int64_t step, std::int64_t period_us) {
  return step * period_us;
}

inline std::int64_t wallUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Waits for LCM traffic for at most timeout_ms; returns false on error.
[[nodiscard]] inline bool handleFor(lcm::LCM& lcm, int timeout_ms) {
  return lcm.handleTimeout(timeout_ms) >= 0;
}

}  // namespace airtube::hil
