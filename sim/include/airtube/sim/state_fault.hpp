#pragma once
/// @file
/// Faults of the state source, injected by the simulator for the flight computer's tests
/// (docs/flight-core.md "Evidence rules"). Each is one fault of the navigation solution as the
/// flight computer receives it; the plant flies on as commanded.

#include <string>
#include <vector>

namespace airtube::sim {

struct StateFault {
  enum class Kind {
    kNone,
    kZerosNewRun,  ///< from at_s for 1 s: beside each real state, a state of zeros (on the
                   ///< ground, at rest) of another run id
    kBadState,     ///< the state at at_s: 0.2 m up and at rest, wherever the vehicle is
    kFreeze,       ///< from at_s on: the state of at_s again and again (real time only)
    kStopAbove,    ///< once the vehicle is higher than height_m: no state ever again (real time
                   ///< only; the record keeps the truth)
    kPause,        ///< at at_s: nothing for kPauseS of wall time, then on (lockstep: the flight
                   ///< computer's clock takes it to the ladder, and the states that come back
                   ///< are flown by the closed-loop descent)
  };
  /// kPause's length: longer than the core's resume limit (CoreConfig::stale_resume_s, 2 s).
  static constexpr double kPauseS = 3.0;
  Kind kind = Kind::kNone;
  double at_s = 0;
  double height_m = 0;
  /// True for the faults that only real time can fly (a lockstep simulator steps on answers to
  /// its states).
  [[nodiscard]] bool needsRealTime() const {
    return kind == Kind::kFreeze || kind == Kind::kStopAbove;
  }
};

/// Parses "zeros-new-run@T", "bad-state@T", "freeze@T", "pause@T" or "stop-above@H" (seconds,
/// metres). False, with the reason in `error`, for anything else.
[[nodiscard]] bool parseStateFault(const std::string& text, StateFault& out, std::string& error);
/// A comma-separated list of them, e.g. "pause@30,bad-state@50" (applied in that order).
[[nodiscard]] bool parseStateFaults(const std::string& text, std::vector<StateFault>& out,
                                    std::string& error);

}  // namespace airtube::sim
