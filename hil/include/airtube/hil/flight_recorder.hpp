#pragma once
/// @file
/// The flight recorder: an LCM node that writes every message of one channel prefix into an
/// LCM log (lcm-logger's format, so lcm-logplayer and airtube-report read it) and takes part in
/// the lockstep. Once it holds every message of a step (the step's state, the flight
/// computer's ESC command and controller status, the bridge's motor forces) and has handed
/// them to the operating system, it acknowledges the step on RECORDER_ACK; a lockstep
/// simulator started with --recorder advances only then. So the log cannot fall behind the
/// flight, whatever the machine's load: the flight waits for it instead.
///
/// A step message that never reaches the recorder is asked for again by the simulator (it
/// publishes the state once more; the flight computer and the bridge answer a repeated state
/// with the same command and forces). Messages outside the per-step set (heartbeats,
/// telemetry, anything else on the prefix) are written as they come.
///
/// With the vehicle key, only messages whose signature checks count towards a step (a forged
/// message is written, as evidence, but never completes a step); without one (an --insecure
/// run) every decodable message counts.
///
/// Floods are bounded: every message the vehicle's processes signed is written; of the rest
/// (unsigned, forged, replayed, undecodable: evidence) at most `evidence_bytes_per_step` bytes
/// are written between two acknowledged steps, and the others only counted. So the log grows
/// by at most that much a step over what the flight itself sends, whatever arrives, and
/// drain() ends within its time limit however much still arrives.

#include <cstdint>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"

namespace airtube::hil {

struct RecorderOptions {
  std::string url = kDefaultLcmUrl;
  std::string prefix = kDefaultPrefix;
  std::string log_path;           ///< the LCM log written (replaced if it exists)
  bool expect_command = true;     ///< ESC_COMMAND is part of a step (false: PIL before it had it)
  bool expect_truth = true;       ///< TRUTH (the simulator's true state) is part of a step
  bool acknowledge = true;        ///< publish RECORDER_ACK (false: a plain logger)
  double heartbeat_period_s = 1;  ///< wall time between the recorder's heartbeats
  /// Evidence written between two acknowledged steps at most (bytes of messages that are not
  /// the vehicle's own); the rest is counted, not written.
  std::int64_t evidence_bytes_per_step = 16384;
  bool quiet = false;
};

/// Counts for the summary and the tests.
struct RecorderCounters {
  std::int64_t events = 0;  ///< messages written to the log
  std::int64_t bytes = 0;   ///< their payload bytes
  std::int64_t steps_acknowledged = 0;
  std::int64_t step_messages = 0;         ///< messages that counted towards a step
  std::int64_t not_counted = 0;           ///< written but refused for a step (undecodable, forged)
  std::int64_t evidence_written = 0;      ///< messages that are not the vehicle's, written
  std::int64_t evidence_not_written = 0;  ///< the same beyond the budget: counted only
  std::int64_t other_run_states = 0;      ///< states of another run id, not (yet) confirmed
  std::int64_t write_errors = 0;          ///< events the file refused (the recorder then fails)
};

class FlightRecorder {
 public:
  /// States of another run id in a row that make it the simulator's (as the flight computer's
  /// state gate: app::StateIntake::Config::confirm_count); the report reads a log so too.
  static constexpr int kRunConfirmStates = 3;

  /// `key` null: an insecure run (nothing signed or checked).
  FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, const link::SigningKey* key);
  /// With a key ring (one that holds every sender's keys for the prefix); null: insecure.
  FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, const KeyRing* ring);
  /// Insecure: nothing checked.
  FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, std::nullptr_t)
      : FlightRecorder(lcm, o, static_cast<const KeyRing*>(nullptr)) {}

 private:
  /// `owned`, when set, is the ring (built from a master key); else `ring`.
  FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, const KeyRing* ring,
                 std::optional<KeyRing> owned);

 public:
  ~FlightRecorder();
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;

  /// Opens the log; false, with the reason on stderr, when it cannot be written.
  [[nodiscard]] bool open();
  /// Handles traffic for at most `timeout_ms`; false on an LCM or write error.
  [[nodiscard]] bool spinOnce(int timeout_ms);
  /// Writes whatever is still queued (a stop): handles until nothing arrives for `quiet_ms`, or
  /// for `max_ms` in all (a flood never ends by itself).
  void drain(int quiet_ms, int max_ms = 2000);
  /// Flushes and closes the log, publishes a finished heartbeat.
  void close();

  const RecorderCounters& counters() const { return counters_; }
  /// Utime of the newest step held complete (-1: none yet).
  std::int64_t lastStepUtime() const { return last_complete_utime_; }
  std::string summary() const;

 private:
  enum StepPart : std::uint8_t { kState = 1, kCommand = 2, kStatus = 4, kForces = 8, kTruth = 16 };
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  struct StepMessage {
    std::int64_t utime = 0;      ///< the step (the state's utime)
    std::uint8_t part = kState;  ///< StepPart bits
    std::int64_t boot_id = 0;    ///< the simulator's run id (states only)
  };
  /// The step a message belongs to and its part of the step (decoded once); false for other
  /// messages.
  [[nodiscard]] bool stepOf(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                            StepMessage& out) const;
  /// The signature check of a message (with the key; true without one).
  [[nodiscard]] bool genuine(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  [[nodiscard]] bool writeEvent(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  /// One more state of run `boot_id` in a row; true once kRunConfirmStates have come.
  [[nodiscard]] bool confirmRun(std::int64_t boot_id);
  void acknowledge(std::int64_t utime);

  void heartbeat(ProcessState state);

  lcm::LCM& lcm_;
  RecorderOptions o_;
  std::optional<KeyRing> owned_;  ///< the master's ring, when built from the master key
  const KeyRing* ring_ = nullptr;
  SignedBus bus_;
  Channels ch_;
  std::unique_ptr<lcm::LogFile> log_;
  link::ReplayGuard guard_;
  std::map<std::int64_t, std::uint8_t> parts_;  ///< utime -> parts held, for open steps only
  std::uint8_t complete_mask_ = 0;
  std::int64_t last_complete_utime_ = -1, heartbeat_seq_ = 0, boot_id_ = 0, state_boot_id_ = 0;
  std::int64_t last_heartbeat_wall_us_ = 0;
  std::int64_t evidence_bytes_this_step_ = 0;  ///< since the last acknowledged step
  std::int64_t candidate_boot_id_ = 0;         ///< another run id seen in the states
  int candidate_states_ = 0;                   ///< its states in a row
  bool failed_ = false;
  RecorderCounters counters_;
};

}  // namespace airtube::hil
