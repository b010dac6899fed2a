#include "airtube/hil/command_selector.hpp"

#include <cmath>

#include "airtube/hil/lcm_translate.hpp"

namespace airtube::hil {
namespace {

std::size_t slot(Computer c) {
  return static_cast<std::size_t>(c);
}
Computer other(Computer c) {
  return c == Computer::kA ? Computer::kB : Computer::kA;
}

bool nominal(const OfferedCommand& c) {
  return c.rung == app::Rung::kNominal && c.phase == app::Phase::kFlying;
}

}  // namespace

void CommandSelector::offer(Computer from, const OfferedCommand& c) {
  if (c.state_utime <= last_decided_utime_) {
    ++counters_.stale_offers;  // a replay, or an answer after its step was decided
    return;
  }
  pending_[slot(from)] = c;
}

StepVerdict CommandSelector::decide(std::int64_t state_utime) {
  StepVerdict v;
  v.state_utime = state_utime;
  ++counters_.steps;
  auto forStep = [&](Computer c) -> const OfferedCommand* {
    const auto& p = pending_[slot(c)];
    return p && p->state_utime == state_utime ? &*p : nullptr;
  };
  const OfferedCommand* mine = forStep(active_);
  const OfferedCommand* theirs = forStep(other(active_));
  const bool mine_restarted =
      mine != nullptr && boot_id_[slot(active_)] != 0 && mine->boot_id != boot_id_[slot(active_)];
  for (const Computer c : {Computer::kA, Computer::kB}) {
    if (const OfferedCommand* o = forStep(c)) boot_id_[slot(c)] = o->boot_id;
  }
  if (mine_restarted && theirs != nullptr && nominal(*theirs)) {
    // Back from a restart, cold (no warm start, no estimate of its own): the standby flies on.
    active_ = other(active_);
    v.switched = SwitchReason::kRestarted;
    ++counters_.switches_restarted;
    disagreeing_steps_ = 0;
  } else if (mine == nullptr && theirs != nullptr) {
    active_ = other(active_);
    v.switched = SwitchReason::kMissing;
    ++counters_.switches_missing;
  } else if (mine != nullptr && theirs != nullptr) {
    if (isFailsafe(mine->rung, mine->phase) && nominal(*theirs)) {
      active_ = other(active_);
      v.switched = SwitchReason::kFailsafe;
      ++counters_.switches_failsafe;
      disagreeing_steps_ = 0;
    } else {
      double largest_n = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        largest_n = std::fmax(largest_n, std::fabs(mine->force_n[i] - theirs->force_n[i]));
      }
      disagreeing_steps_ = largest_n > config_.disagreement_bound_n ? disagreeing_steps_ + 1 : 0;
      if (disagreeing_steps_ >= config_.disagreement_steps) ladder_ = true;
    }
  }
  if (forStep(active_) != nullptr) v.commander = active_;
  v.ladder = ladder_;
  if (ladder_) ++counters_.ladder_steps;
  last_decided_utime_ = state_utime;
  for (auto& p : pending_) {
    if (p && p->state_utime <= state_utime) p.reset();  // a later step's command waits for it
  }
  return v;
}

}  // namespace airtube::hil
