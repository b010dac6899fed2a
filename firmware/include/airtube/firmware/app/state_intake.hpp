#pragma once
/// @file
/// The flight computer's time and sequence gate for vehicle states, the same on every transport.
///
/// A state carries the source's time (utime, us) and the source's run id (boot id, changed at every
/// start of the simulator or estimator). Rules (docs/flight-core.md "The flight-computer core"):
///  - same run, utime equal to the last accepted: a repeat (answered again, never re-flown);
///  - same run, newer than the last and at most `window_ahead_us` ahead of it: accepted;
///  - same run, older, or further ahead: refused and counted; the next good state is flown;
///  - so that no state, forged or not, can lock the gate, a run of `confirm_count` refused states
///    that are consistent among themselves (each not older than the one before and inside the
///    window of it; a state sent again counts) re-anchors the gate on them (a resync, counted);
///  - another run id: refused and counted until `confirm_count` consistent states of that run in
///    a row have arrived; then the gate switches to it (a restart, counted). A time jump alone
///    never counts as a restart.
/// Plain data, no heap.

#include <cstdint>

namespace airtube::app {

enum class IntakeVerdict : std::uint8_t {
  kAccepted = 0,  ///< a fresh state of the current run
  kRestart,       ///< a fresh state that starts another run (the gate switched to it)
  kResync,        ///< a fresh state of the current run after a re-anchoring
  kRepeat,        ///< the last accepted state again
  kOld,           ///< refused: not newer than the last accepted
  kAhead,         ///< refused: further ahead than the window
  kOtherRun,      ///< refused: another run id, not yet confirmed
  kBadTime,       ///< refused: negative time
};

/// True for the verdicts after which the state is flown.
[[nodiscard]] inline bool isNewState(IntakeVerdict v) {
  return v == IntakeVerdict::kAccepted || v == IntakeVerdict::kRestart ||
         v == IntakeVerdict::kResync;
}
const char* toString(IntakeVerdict v);

struct IntakeCounters {
  std::uint32_t accepted = 0, repeats = 0, old = 0, ahead = 0, other_run = 0, bad_time = 0;
  std::uint32_t resyncs = 0, restarts = 0;
  std::uint32_t refused() const { return old + ahead + other_run + bad_time; }
};

class StateIntake {
 public:
  struct Config {
    std::int64_t window_ahead_us = 1000000;  ///< 1 s: ten control periods
    int confirm_count = 3;                   ///< consistent states that re-anchor or restart
  };

  StateIntake() = default;
  explicit StateIntake(const Config& c) : config_(c) {}

  /// Judges one state's time and run id; updates the gate. With `restart_allowed` false another
  /// run id is never confirmed (the caller's veto: e.g. airborne, with a state that is not on
  /// the ground, which no restarted simulator sends).
  [[nodiscard]] IntakeVerdict offer(std::int64_t utime_us, std::uint32_t boot_id,
                                    bool restart_allowed = true);
  /// Forgets everything: the next state is accepted as the first of its run.
  void reset();
  /// The next first state belongs to a run already under way since `run_start_utime` (a flight
  /// computer reset in flight): its mission time counts from there, not from that state.
  void joinRunStartedAt(std::int64_t run_start_utime) { join_run_start_utime_ = run_start_utime; }

  [[nodiscard]] bool started() const { return started_; }
  std::uint32_t bootId() const { return boot_id_; }
  std::int64_t lastUtime() const { return last_utime_; }
  /// utime of the first state of the current run (its mission time 0).
  std::int64_t runStartUtime() const { return run_start_utime_; }
  const IntakeCounters& counters() const { return counters_; }
  const Config& config() const { return config_; }

 private:
  /// A chain of refused states that agree with each other.
  struct Streak {
    std::uint32_t boot_id = 0;
    std::int64_t first_utime = 0, last_utime = 0;
    int count = 0;
  };
  [[nodiscard]] bool extend(Streak& s, std::int64_t utime_us, std::uint32_t boot_id) const;

  Config config_;
  bool started_ = false;
  std::uint32_t boot_id_ = 0;
  std::int64_t last_utime_ = 0, run_start_utime_ = 0;
  std::int64_t join_run_start_utime_ = -1;  ///< -1: the first state starts the run
  Streak streak_;
  IntakeCounters counters_;
};

}  // namespace airtube::app
