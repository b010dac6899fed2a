#include "airtube/firmware/app/state_intake.hpp"

namespace airtube::app {

const char* toString(IntakeVerdict v) {
  switch (v) {
    case IntakeVerdict::kAccepted:
      return "accepted";
    case IntakeVerdict::kRestart:
      return "restart";
    case IntakeVerdict::kResync:
      return "resync";
    case IntakeVerdict::kRepeat:
      return "repeat";
    case IntakeVerdict::kOld:
      return "old";
    case IntakeVerdict::kAhead:
      return "ahead";
    case IntakeVerdict::kOtherRun:
      return "other run";
    case IntakeVerdict::kBadTime:
      return "bad time";
  }
  return "unknown";
}

void StateIntake::reset() {
  started_ = false;
  streak_ = Streak{};
  join_run_start_utime_ = -1;
}

bool StateIntake::extend(Streak& s, std::int64_t utime_us, std::uint32_t boot_id) const {
  // Not older than the one before: a source that sends a refused state again (a lockstep
  // simulator asking again for its answer) confirms it.
  const bool continues = s.count > 0 && s.boot_id == boot_id && utime_us >= s.last_utime &&
                         utime_us - s.last_utime <= config_.window_ahead_us;
  if (!continues) {
    s.count = 0;
    s.first_utime = utime_us;
  }
  s.boot_id = boot_id;
  s.last_utime = utime_us;
  ++s.count;
  return s.count >= config_.confirm_count;
}

IntakeVerdict StateIntake::offer(std::int64_t utime_us, std::uint32_t boot_id,
                                 bool restart_allowed) {
  if (utime_us < 0) {
    ++counters_.bad_time;
    return IntakeVerdict::kBadTime;
  }
  if (!started_) {
    started_ = true;
    boot_id_ = boot_id;
    last_utime_ = utime_us;
    run_start_utime_ = join_run_start_utime_ >= 0 && join_run_start_utime_ <= utime_us
                           ? join_run_start_utime_
                           : utime_us;
    streak_ = Streak{};
    ++counters_.accepted;
    return IntakeVerdict::kAccepted;
  }
  if (boot_id == boot_id_) {
    if (utime_us == last_utime_) {
      ++counters_.repeats;
      return IntakeVerdict::kRepeat;
    }
    if (utime_us > last_utime_ && utime_us - last_utime_ <= config_.window_ahead_us) {
      last_utime_ = utime_us;
      streak_ = Streak{};
      ++counters_.accepted;
      return IntakeVerdict::kAccepted;
    }
    const bool old = utime_us < last_utime_;
    if (extend(streak_, utime_us, boot_id)) {
      // The refused states agree among themselves: the gate's anchor was the odd one out.
      last_utime_ = utime_us;
      streak_ = Streak{};
      ++counters_.resyncs;
      return IntakeVerdict::kResync;
    }
    if (old) {
      ++counters_.old;
      return IntakeVerdict::kOld;
    }
    ++counters_.ahead;
    return IntakeVerdict::kAhead;
  }
  if (extend(streak_, utime_us, boot_id) && restart_allowed) {
    boot_id_ = boot_id;
    last_utime_ = utime_us;
    run_start_utime_ = streak_.first_utime;  // that run's mission time starts at its first state
    streak_ = Streak{};
    ++counters_.restarts;
    return IntakeVerdict::kRestart;
  }
  ++counters_.other_run;
  return IntakeVerdict::kOtherRun;
}

}  // namespace airtube::app
