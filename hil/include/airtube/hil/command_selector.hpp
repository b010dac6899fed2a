#pragma once
/// @file
/// Which of two flight computers commands the ESCs, step by step, as a dual-input ESC or a
/// command selector in the bridge decides it. The active computer keeps command until:
/// - its command for a step is missing when the step's period ends, and the standby's is there;
/// - it reports a failsafe rung (flying on the ladder's descent or below) while the standby is
///   nominal;
/// - it restarted (its boot id changed: it comes back cold) while the standby is nominal: it
///   rejoins as the standby;
/// - the two disagree beyond a bound on any motor force for a number of steps in a row. Neither
///   side can then be shown healthy, so the verdict is the ladder, never a vote of one.
/// It decides on what it is offered only: the caller offers verified messages (signed, fresh),
/// and a command for a step already decided (a replay) is ignored.

#include <array>
#include <cstdint>
#include <optional>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/lcm_bus.hpp"

namespace airtube::hil {

/// One computer's command for a step, with what its status said.
struct OfferedCommand {
  std::int64_t state_utime = 0;
  std::array<double, 4> force_n{};  ///< the four motor forces it commands (N)
  app::Rung rung = app::Rung::kNominal;
  app::Phase phase = app::Phase::kFlying;
  std::int64_t boot_id = 0;  ///< the computer's run: a change is a restart
};

struct SelectorConfig {
  double disagreement_bound_n = 500;  ///< largest difference on any motor tolerated
  int disagreement_steps = 3;         ///< steps in a row beyond it before the ladder
};

enum class SwitchReason : std::uint8_t { kNone, kMissing, kFailsafe, kRestarted };

struct StepVerdict {
  std::int64_t state_utime = 0;
  std::optional<Computer> commander;  ///< whose command reaches the ESCs (none: neither came)
  SwitchReason switched = SwitchReason::kNone;  ///< why command changed hands at this step
  bool ladder = false;  ///< the two disagree with no healthy side: both must fly the ladder
};

struct SelectorCounters {
  std::int64_t steps = 0, switches_missing = 0, switches_failsafe = 0, switches_restarted = 0;
  std::int64_t ladder_steps = 0;
  std::int64_t stale_offers = 0;  ///< commands for a step already decided (replays), ignored
};

class CommandSelector {
 public:
  explicit CommandSelector(const SelectorConfig& config = {}) : config_(config) {}

  /// A verified command of `from` for the step of `c.state_utime`.
  void offer(Computer from, const OfferedCommand& c);
  /// The step of `state_utime` is over (its period ended, or both answered): who commands it.
  [[nodiscard]] StepVerdict decide(std::int64_t state_utime);

  [[nodiscard]] Computer active() const { return active_; }
  [[nodiscard]] const SelectorCounters& counters() const { return counters_; }

 private:
  SelectorConfig config_;
  Computer active_ = Computer::kA;
  std::array<std::optional<OfferedCommand>, 2> pending_{};
  std::array<std::int64_t, 2> boot_id_{0, 0};  ///< each computer's run, as last decided
  std::int64_t last_decided_utime_ = -1;
  int disagreeing_steps_ = 0;
  bool ladder_ = false;
  SelectorCounters counters_;
};

}  // namespace airtube::hil
