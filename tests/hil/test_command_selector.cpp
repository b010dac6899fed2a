// The hot standby's command selector (command_selector.hpp): the active computer keeps command
// while it answers and is nominal; a missing command or a failsafe beside a nominal standby hands
// command over at that step; a lasting disagreement with no healthy side is the ladder, never a
// switch; a replayed command changes nothing.
#include <catch2/catch.hpp>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/command_selector.hpp"

using namespace airtube;
using hil::Computer;

namespace {

constexpr std::int64_t kPeriod = app::kControlPeriodUs;

hil::OfferedCommand command(std::int64_t step, double force_n = 1962,
                            app::Rung rung = app::Rung::kNominal) {
  hil::OfferedCommand c;
  c.state_utime = step * kPeriod;
  c.force_n = {force_n, force_n, force_n, force_n};
  c.rung = rung;
  c.phase = app::Phase::kFlying;
  return c;
}

}  // namespace

TEST_CASE("two nominal computers that agree: the active one keeps command", "[selector]") {
  hil::CommandSelector s;
  for (int k = 0; k < 20; ++k) {
    s.offer(Computer::kA, command(k));
    s.offer(Computer::kB, command(k, 1962 + 100));  // within the bound
    const hil::StepVerdict v = s.decide(k * kPeriod);
    CHECK(v.commander == Computer::kA);
    CHECK(v.switched == hil::SwitchReason::kNone);
    CHECK_FALSE(v.ladder);
  }
  CHECK(s.counters().switches_missing + s.counters().switches_failsafe == 0);
}

TEST_CASE("a missing command hands command to the standby at that step, for good", "[selector]") {
  hil::CommandSelector s;
  for (int k = 0; k < 5; ++k) {
    s.offer(Computer::kA, command(k));
    s.offer(Computer::kB, command(k));
    REQUIRE(s.decide(k * kPeriod).commander == Computer::kA);
  }
  s.offer(Computer::kB, command(5));  // A is silent (killed) at step 5
  const hil::StepVerdict v = s.decide(5 * kPeriod);
  CHECK(v.commander == Computer::kB);
  CHECK(v.switched == hil::SwitchReason::kMissing);
  for (int k = 6; k < 10; ++k) {  // A comes back (restarted): B keeps command
    s.offer(Computer::kA, command(k));
    s.offer(Computer::kB, command(k));
    CHECK(s.decide(k * kPeriod).commander == Computer::kB);
  }
  CHECK(s.counters().switches_missing == 1);
  // Neither answers: no command for the step, and no switch.
  const hil::StepVerdict none = s.decide(10 * kPeriod);
  CHECK_FALSE(none.commander.has_value());
  CHECK(s.active() == Computer::kB);
}

TEST_CASE("the active computer's failsafe beside a nominal standby hands command over",
          "[selector]") {
  hil::CommandSelector s;
  s.offer(Computer::kA, command(0, 1900, app::Rung::kDescent));
  s.offer(Computer::kB, command(0));
  const hil::StepVerdict v = s.decide(0);
  CHECK(v.commander == Computer::kB);
  CHECK(v.switched == hil::SwitchReason::kFailsafe);
  // Both on the ladder: nothing to hand over to.
  s.offer(Computer::kA, command(1, 1900, app::Rung::kDescent));
  s.offer(Computer::kB, command(1, 1900, app::Rung::kDescent));
  CHECK(s.decide(kPeriod).commander == Computer::kB);
  // A position hold is not the failsafe descent: no switch for it.
  hil::CommandSelector hold;
  hold.offer(Computer::kA, command(0, 1962, app::Rung::kPositionHold));
  hold.offer(Computer::kB, command(0));
  CHECK(hold.decide(0).commander == Computer::kA);
}

TEST_CASE("a lasting disagreement with no healthy side is the ladder, never a switch",
          "[selector]") {
  hil::SelectorConfig config;
  config.disagreement_bound_n = 500;
  config.disagreement_steps = 3;
  hil::CommandSelector s(config);
  for (int k = 0; k < 2; ++k) {  // two steps apart: not yet
    s.offer(Computer::kA, command(k, 1962));
    s.offer(Computer::kB, command(k, 3000));
    const hil::StepVerdict v = s.decide(k * kPeriod);
    CHECK_FALSE(v.ladder);
    CHECK(v.commander == Computer::kA);
  }
  s.offer(Computer::kA, command(2, 1962));
  s.offer(Computer::kB, command(2, 3000));
  const hil::StepVerdict v = s.decide(2 * kPeriod);
  CHECK(v.ladder);
  CHECK(v.commander == Computer::kA);  // no vote of one
  CHECK(v.switched == hil::SwitchReason::kNone);
  // An agreement in between starts the count again.
  hil::CommandSelector t(config);
  for (int k = 0; k < 6; ++k) {
    t.offer(Computer::kA, command(k, 1962));
    t.offer(Computer::kB, command(k, k % 3 == 2 ? 1962 : 3000));
    CHECK_FALSE(t.decide(k * kPeriod).ladder);
  }
}

TEST_CASE("the disagreement bound's edge: just past it counts, just inside it does not",
          "[selector]") {
  hil::SelectorConfig config;
  config.disagreement_bound_n = 500;
  config.disagreement_steps = 3;
  for (const double apart_n :
       {1.1 * config.disagreement_bound_n, 0.9 * config.disagreement_bound_n}) {
    hil::CommandSelector s(config);
    bool ladder = false;
    for (int k = 0; k < config.disagreement_steps; ++k) {
      s.offer(Computer::kA, command(k, 1962));
      s.offer(Computer::kB, command(k, 1962 + apart_n));
      ladder = s.decide(k * kPeriod).ladder;
    }
    INFO(apart_n << " N apart for " << config.disagreement_steps << " steps");
    CHECK(ladder == (apart_n > config.disagreement_bound_n));
  }
}

TEST_CASE("a replayed command changes nothing", "[selector]") {
  hil::CommandSelector s;
  s.offer(Computer::kA, command(0));
  s.offer(Computer::kB, command(0));
  REQUIRE(s.decide(0).commander == Computer::kA);
  // A replay of B's step-0 command, then step 1 with A silent for a moment but answering in time.
  s.offer(Computer::kB, command(0, 9000));
  CHECK(s.counters().stale_offers == 1);
  s.offer(Computer::kA, command(1));
  CHECK(s.decide(kPeriod).commander == Computer::kA);
  // A command for a later step offered early waits for its step.
  s.offer(Computer::kB, command(3));
  s.offer(Computer::kA, command(2));
  CHECK(s.decide(2 * kPeriod).commander == Computer::kA);
  s.offer(Computer::kA, command(3));
  CHECK(s.decide(3 * kPeriod).commander == Computer::kA);
  CHECK(s.counters().switches_missing == 0);
}

TEST_CASE("a computer back from a restart rejoins as the standby", "[selector]") {
  hil::CommandSelector s;
  auto booted = [](std::int64_t k, std::int64_t boot_id, double force_n = 1962) {
    hil::OfferedCommand c = command(k, force_n);
    c.boot_id = boot_id;
    return c;
  };
  for (std::int64_t k = 0; k < 5; ++k) {
    s.offer(Computer::kA, booted(k, 11));
    s.offer(Computer::kB, booted(k, 22));
    REQUIRE(s.decide(k * kPeriod).commander == Computer::kA);
  }
  // A restarted between steps 4 and 5: it answers again, with a new boot id, but cold.
  s.offer(Computer::kA, booted(5, 12, 1962 + 80));
  s.offer(Computer::kB, booted(5, 22));
  const hil::StepVerdict v = s.decide(5 * kPeriod);
  CHECK(v.commander == Computer::kB);
  CHECK(v.switched == hil::SwitchReason::kRestarted);
  CHECK(s.counters().switches_restarted == 1);
  // Its new boot id is now the one it has: no further switch, B keeps command.
  for (std::int64_t k = 6; k < 10; ++k) {
    s.offer(Computer::kA, booted(k, 12));
    s.offer(Computer::kB, booted(k, 22));
    const hil::StepVerdict w = s.decide(k * kPeriod);
    CHECK(w.commander == Computer::kB);
    CHECK(w.switched == hil::SwitchReason::kNone);
  }
  // The standby's restart takes nothing from the active computer.
  s.offer(Computer::kA, booted(10, 13));
  s.offer(Computer::kB, booted(10, 22));
  CHECK(s.decide(10 * kPeriod).commander == Computer::kB);
}
