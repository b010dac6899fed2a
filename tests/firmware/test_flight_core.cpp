// The flight computer's core on the host: the state gate, the route's phases (arming, ground
// idle at a dwell, the last landing, disarmed), the route lock, per-ESC re-arming, and every
// rung of the failsafe ladder forced in turn (a tiny iteration cap, a full working set, NaN
// states, stale states), with the time to reach each rung and the descent rate.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/app/state_intake.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/firmware/model/linear_model.hpp"

using namespace airtube;
using app::Phase;
using app::Rung;

namespace {

constexpr std::int64_t kPeriodUs = app::kControlPeriodUs;

/// The linear hover model as the plant, with the ground at z = 0 (resting below its weight).
struct GroundPlant {
  model::DiscreteLinearModel<double> m =
      model::discretize(model::continuousLinearModel(model::VehicleParams<double>()), 0.1,
                        model::Discretization::kForwardEuler);
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  void step(const Eigen::Vector4d& u) {
    x = m.a * x + m.b * u + m.c;
    if (x(2) <= 0) {
      x(2) = 0;
      if (x(5) < 0) x(5) = 0;
      if (u.sum() <= 800 * 9.81) {
        x.segment<3>(3).setZero();
        x(6) = x(7) = 0;
        x.tail<3>().setZero();
      }
    }
  }
};

/// A -> B (2 km east) -> C (1.5 km north of B), 60 m cruise at 30 m/s, 5 s dwell at B.
route::RouteDescription threeStops() {
  route::RouteDescription d;
  d.num_stops = 3;
  d.limits.cruise_altitude_m = 60;
  d.limits.cruise_speed_mps = 30;
  d.limits.dwell_s = 5;
  d.stop[1] = {2000, 0, 0};
  d.stop[2] = {2000, 1500, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  std::strcpy(d.stop_name[2], "C");
  return d;
}

control::MpcConfig config(int max_iterations = 500) {
  control::MpcConfig c;
  c.tube_radius_m = 10;
  c.max_iterations = max_iterations;
  return c;
}

app::StateSample sampleOf(const Eigen::Matrix<double, 12, 1>& x, std::int64_t k,
                          std::uint32_t boot = 1) {
  app::StateSample s;
  s.utime_us = k * kPeriodUs;
  s.boot_id = boot;
  for (int i = 0; i < 12; ++i) s.x[i] = x(i);
  return s;
}

/// One step of the closed loop at step k: the state (possibly altered) into the core, the
/// command onto the plant. Returns the command.
app::CoreCommand stepLoop(app::FlightCore<double>& core, GroundPlant& plant, std::int64_t k,
                          const app::StateSample* replace = nullptr) {
  app::CoreCommand c;
  const app::StateSample s = replace ? *replace : sampleOf(plant.x, k);
  REQUIRE(core.onState(s, static_cast<std::uint64_t>(k * kPeriodUs), c));
  plant.step(c.force_n);
  return c;
}

app::FlightCore<double> g_core;

/// A core whose navigation jump gate never fires: the tests below move the plant's vehicle at
/// once (a push the plant cannot produce), which the gate would refuse as a jump of the
/// navigation solution (that is tested in test_nav_filter.cpp and the flight tests).
app::CoreConfig withoutJumpGate() {
  app::CoreConfig c;
  c.nav.gate_position_m = 1e9;
  c.nav.gate_velocity_mps = 1e9;
  c.nav.gate_angle_rad = 1e9;
  return c;
}

void load(app::FlightCore<double>& core, const control::MpcConfig& c,
          const app::CoreConfig& core_config = {}) {
  core.powerOnReset();
  core.configure(core_config);
  REQUIRE(core.loadRoute(threeStops(), c, 2.0) == app::RouteLoad::kOk);
}

/// Flies until step `until` or the core disarms; returns the last step flown.
std::int64_t flyTo(app::FlightCore<double>& core, GroundPlant& plant, std::int64_t from,
                   std::int64_t until) {
  std::int64_t k = from;
  for (; k < until && !core.finished(); ++k) stepLoop(core, plant, k);
  return k;
}

}  // namespace

TEST_CASE("the state gate: window, repeats, resync and restarts that cannot lock it",
          "[core][intake]") {
  app::StateIntake gate;  // 1 s window, 3 states to confirm
  using V = app::IntakeVerdict;
  CHECK(gate.offer(0, 5) == V::kAccepted);
  CHECK(gate.offer(100000, 5) == V::kAccepted);
  CHECK(gate.offer(100000, 5) == V::kRepeat);
  CHECK(gate.offer(0, 5) == V::kOld);
  CHECK(gate.offer(-1, 5) == V::kBadTime);
  // A forged state an hour ahead is refused; the next real one is flown.
  CHECK(gate.offer(3600000000, 5) == V::kAhead);
  CHECK(gate.offer(200000, 5) == V::kAccepted);
  // Inside the window (a few lost states) is accepted; 1 s is the edge.
  CHECK(gate.offer(1200000, 5) == V::kAccepted);
  CHECK(gate.offer(2200001, 5) == V::kAhead);
  // The source's clock really jumped: three consistent states re-anchor the gate.
  CHECK(gate.offer(9000000, 5) == V::kAhead);
  CHECK(gate.offer(9100000, 5) == V::kAhead);
  CHECK(gate.offer(9200000, 5) == V::kResync);
  CHECK(gate.offer(9300000, 5) == V::kAccepted);
  // A forged state inside the window moved the anchor ahead: the real states, refused as old,
  // re-anchor after three (no lock-out beyond that).
  CHECK(gate.offer(10200000, 5) == V::kAccepted);  // forged, 0.9 s ahead
  CHECK(gate.offer(9400000, 5) == V::kOld);
  CHECK(gate.offer(9500000, 5) == V::kOld);
  CHECK(gate.offer(9600000, 5) == V::kResync);
  // Another run id: refused until three of its states agree (a retry counts), then a restart
  // whose mission time starts at its first state.
  CHECK(gate.offer(0, 6) == V::kOtherRun);
  CHECK(gate.offer(0, 6) == V::kOtherRun);
  CHECK(gate.offer(100000, 6) == V::kRestart);
  CHECK(gate.runStartUtime() == 0);
  CHECK(gate.bootId() == 6u);
  CHECK(gate.offer(9700000, 5) == V::kOtherRun);  // the old run is now the other one
  // The caller's veto: a new run is never confirmed while it is withheld.
  for (int i = 0; i < 5; ++i) CHECK(gate.offer(200000 + i * 100000, 7, false) == V::kOtherRun);
  CHECK(gate.bootId() == 6u);
  const app::IntakeCounters& c = gate.counters();
  CHECK(c.ahead == 4);
  CHECK(c.old == 3);
  CHECK(c.other_run == 8);
  CHECK(c.resyncs == 2);
  CHECK(c.restarts == 1);
  CHECK(c.bad_time == 1);
}

TEST_CASE("the state gate: refused states of different runs never add up to a restart",
          "[core][intake]") {
  app::StateIntake gate;  // 3 states to confirm
  using V = app::IntakeVerdict;
  CHECK(gate.offer(0, 5) == V::kAccepted);
  // Forgeries under two run ids, interleaved, each in order: no three of one run in a row.
  for (int i = 0; i < 6; ++i) {
    CHECK(gate.offer(100000 + i * 100000, i % 2 == 0 ? 8u : 9u) == V::kOtherRun);
  }
  CHECK(gate.bootId() == 5u);
  CHECK(gate.counters().restarts == 0);
  // Ahead of the window in the flown run, but alternating with another run's: no resync either.
  for (int i = 0; i < 6; ++i) {
    const bool own = i % 2 == 0;
    CHECK(gate.offer(5000000 + i * 100000, own ? 5u : 8u) == (own ? V::kAhead : V::kOtherRun));
  }
  CHECK(gate.counters().resyncs == 0);
}

TEST_CASE("states of another run id do not restart a flight in the air", "[core][intake]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 300);
  REQUIRE(plant.x(2) > 50);
  // Forged: a new run id, airborne, consistent times: refused however many.
  app::CoreCommand c;
  for (int i = 0; i < 5; ++i) {
    CHECK_FALSE(g_core.onState(sampleOf(plant.x, k + i, /*boot=*/99), k * kPeriodUs, c));
  }
  CHECK(g_core.counters().restarts == 0);
  CHECK(g_core.intakeCounters().other_run == 5);
  // The real run goes on.
  c = stepLoop(g_core, plant, k);
  CHECK(c.rung == Rung::kNominal);
  CHECK(c.armed);
  // States of a new run that claim the ground are refused too: the core's own record says
  // the vehicle is 50 m up.
  Eigen::Matrix<double, 12, 1> ground = Eigen::Matrix<double, 12, 1>::Zero();
  for (int i = 0; i < 5; ++i) {
    static_cast<void>(g_core.onState(sampleOf(ground, i, 100), (k + 1 + i) * kPeriodUs, c));
  }
  CHECK(g_core.counters().restarts == 0);
  CHECK(stepLoop(g_core, plant, k + 1).rung == Rung::kNominal);
  // On the ground in the arming sequence (the core's record: states on the ground, motors
  // below the weight), a restarted simulator's run is taken.
  load(g_core, config());
  GroundPlant on_ground;
  flyTo(g_core, on_ground, 0, 4);
  for (int i = 0; i < 3; ++i) {
    static_cast<void>(g_core.onState(sampleOf(ground, i, 100), (5 + i) * kPeriodUs, c));
  }
  CHECK(g_core.counters().restarts == 1);
  CHECK_FALSE(c.armed);  // the flight begins again: arming
}

TEST_CASE("a route's phases: arming, ground idle at the dwell, the last landing, disarmed",
          "[core]") {
  load(g_core, config());
  // Locked out of nothing on the ground: a new route loads before the first state.
  REQUIRE(g_core.loadRoute(threeStops(), config(), 2.0) == app::RouteLoad::kOk);
  GroundPlant plant;
  const route::RoutePlan& plan = g_core.plan();
  std::vector<Phase> phases;
  int idle_steps = 0;
  bool locked_seen = false;
  std::int64_t k = 0;
  for (; k < 6000 && !g_core.finished(); ++k) {
    const app::CoreCommand c = stepLoop(g_core, plant, k);
    if (phases.empty() || phases.back() != c.phase) phases.push_back(c.phase);
    if (k < 5) CHECK_FALSE(c.armed);  // 0.5 s of arming frames
    if (k == 5) CHECK(c.armed);
    if (c.phase == Phase::kGroundIdle) {
      ++idle_steps;
      // Ground idle: every ESC at the documented idle throttle, the vehicle on the ground at B.
      CHECK(c.force_n(0) == Approx(g_core.groundIdleForceN()));
      CHECK(std::fabs(plant.x(0) - 2000) < 2.0);
      CHECK(plant.x(2) == 0.0);
    }
    if (k == 300 && c.phase == Phase::kFlying) {
      // In flight the route is locked.
      CHECK(g_core.loadRoute(threeStops(), config(), 2.0) == app::RouteLoad::kLocked);
      locked_seen = true;
    }
  }
  CHECK(locked_seen);
  CHECK(g_core.counters().routes_refused == 1);
  REQUIRE(g_core.finished());
  CHECK(g_core.missionComplete());
  CHECK(phases == std::vector<Phase>{Phase::kFlying, Phase::kGroundIdle, Phase::kFlying,
                                     Phase::kLanded, Phase::kDisarmed});
  // From the touchdown (counted from 2 s before the plan's landing) to 1 s before the take-off
  // (the spool-up): the 5 s dwell less 1 s, plus up to 2 s of an early touchdown, at 10 Hz.
  CHECK(idle_steps >= 40);
  CHECK(idle_steps <= 60);
  CHECK(k * 0.1 >= plan.durationS());
  CHECK(std::fabs(plant.x(1) - 1500) < 2.0);
  // Disarmed: stop frames, no force; a new route may be loaded again.
  app::CoreCommand c = stepLoop(g_core, plant, k);
  CHECK(c.rung == Rung::kDisarmed);
  CHECK(c.force_n.isZero());
  esc::DshotFrame d;
  REQUIRE(esc::decodeDshot(c.dshot[0], d));
  CHECK(d.kind == esc::DshotKind::kStop);
  CHECK(g_core.loadRoute(threeStops(), config(), 2.0) == app::RouteLoad::kOk);
}

TEST_CASE("an ESC that reports unarmed is re-armed alone, after three frames", "[core][esc]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 200);  // climbing
  const app::CoreCommand before = stepLoop(g_core, plant, k++);
  REQUIRE(before.armed);
  // One frame showing ESC 2 unarmed: not enough; telemetry is asked for every step now.
  g_core.onTelemetry(before.state_utime, 0x0D);
  app::CoreCommand c = stepLoop(g_core, plant, k++);
  CHECK(c.armed);
  CHECK(c.telemetry_request);
  g_core.onTelemetry(c.state_utime, 0x0F);  // it was a glitch: armed again
  c = stepLoop(g_core, plant, k++);
  g_core.onTelemetry(c.state_utime, 0x0D);
  c = stepLoop(g_core, plant, k++);
  g_core.onTelemetry(c.state_utime, 0x0D);
  c = stepLoop(g_core, plant, k++);
  CHECK(c.armed);
  g_core.onTelemetry(c.state_utime, 0x0D);  // the third in a row
  // Telemetry for an older command does not count.
  g_core.onTelemetry(c.state_utime - kPeriodUs, 0x00);
  CHECK(g_core.counters().stale_telemetry == 1);
  c = stepLoop(g_core, plant, k++);
  CHECK(g_core.counters().rearms == 1);
  CHECK(c.throttle_mask == 0x0D);  // ESC 2 gets its arming sequence, the others keep flying
  CHECK_FALSE(c.armed);
  esc::DshotFrame d;
  REQUIRE(esc::decodeDshot(c.dshot[1], d));
  CHECK(d.kind == esc::DshotKind::kStop);
  REQUIRE(esc::decodeDshot(c.dshot[0], d));
  CHECK(d.kind == esc::DshotKind::kThrottle);
  for (int i = 0; i < 5; ++i) c = stepLoop(g_core, plant, k++);
  CHECK(c.throttle_mask == 0x0F);  // 0.5 s later: all four again
}

TEST_CASE("ladder: a position hold lasts hold_max_s at most, then the descent",
          "[core][failsafe]") {
  // Failures in the hold never reach the descent by their count here: only the hold's time
  // bound (2 s) can end it.
  app::CoreConfig core_config = withoutJumpGate();
  core_config.hold_max_s = 2.0;
  core_config.hold_failures_to_descent = 100000;
  load(g_core, config(/*max_iterations=*/1), core_config);
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  REQUIRE(g_core.rung() == Rung::kNominal);
  plant.x(1) += 30;  // far off the route: the one pass a step allows is never enough
  std::int64_t hold_at = -1, descent_at = -1;
  for (const std::int64_t k0 = k; k < k0 + 600 && descent_at < 0; ++k) {
    const app::CoreCommand c = stepLoop(g_core, plant, k);
    if (c.rung == Rung::kPositionHold && hold_at < 0) hold_at = k;
    if (c.rung == Rung::kDescent) descent_at = k;
  }
  REQUIRE(hold_at >= 0);
  REQUIRE(descent_at > hold_at);
  CHECK(descent_at - hold_at == 20);  // 2 s of hold at 10 steps a second
}

TEST_CASE("ladder: a tiny iteration cap goes shifted plan, hold, descent, landed, disarmed",
          "[core][failsafe]") {
  load(g_core, config(/*max_iterations=*/1), withoutJumpGate());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);  // cruising toward B
  REQUIRE(g_core.rung() == Rung::kNominal);
  REQUIRE(plant.x(2) > 50);
  // The vehicle is pushed 30 m off the route: the QP needs many passes, the cap allows one.
  plant.x(1) += 30;
  const std::int64_t k0 = k;
  std::int64_t at[7] = {-1, -1, -1, -1, -1, -1, -1};
  double descent_z0 = 0, descent_t0 = 0, rate_sum = 0;
  int rate_n = 0;
  for (; k < k0 + 3000 && !g_core.finished(); ++k) {
    const app::CoreCommand c = stepLoop(g_core, plant, k);
    const int r = static_cast<int>(c.rung);
    if (at[r] < 0) at[r] = k - k0;
    if (c.rung == Rung::kShiftedPlan)
      CHECK(c.control.status == solver::SolveStatus::kIterationLimit);
    if (c.rung == Rung::kDescent) {
      if (descent_t0 == 0) {
        descent_t0 = k * 0.1;
        descent_z0 = plant.x(2);
      }
      if (plant.x(2) > 10 && k * 0.1 > descent_t0 + 15) {
        rate_sum += plant.x(5);
        ++rate_n;
      }
    }
  }
  INFO("steps to each rung: shifted " << at[1] << ", hold " << at[2] << ", descent " << at[3]
                                      << ", landed " << at[5] << ", disarmed " << at[6]);
  std::printf(
      "ladder from a tiny iteration cap at %.0f m: shifted plan +%.1f s, hold +%.1f s, "
      "descent +%.1f s (%.2f m/s), landed +%.1f s, disarmed +%.1f s\n",
      descent_z0, at[1] * 0.1, at[2] * 0.1, at[3] * 0.1, rate_n ? rate_sum / rate_n : 0.0,
      at[5] * 0.1, at[6] * 0.1);
  CHECK(at[1] == 0);   // at once
  CHECK(at[2] == 10);  // after 10 fallbacks in a row (1 s)
  CHECK(at[3] == 20);  // after 10 more in the hold (2 s in all)
  CHECK(at[4] < 0);    // fresh state all along: never open loop
  REQUIRE(at[5] > at[3]);
  CHECK(at[6] == at[5] + 10);  // 1 s of ground idle
  REQUIRE(rate_n > 10);
  CHECK(rate_sum / rate_n == Approx(-1.5).margin(0.1));  // the documented descent rate
  CHECK(descent_z0 > 50);
  CHECK(g_core.finished());
  CHECK_FALSE(g_core.missionComplete());
  CHECK(plant.x(2) == 0.0);
  CHECK(g_core.counters().failsafe_landings == 1);
}

TEST_CASE("ladder: a full working set falls back to the shifted plan, never to hover trim",
          "[core][failsafe]") {
  load(g_core, config(), withoutJumpGate());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  // 300 m above the reference: every motor wants 0 N on most stages: more bounds than the
  // working set holds.
  plant.x(2) += 300;
  const app::CoreCommand c = stepLoop(g_core, plant, k++);
  CHECK(c.control.status == solver::SolveStatus::kWorkingSetFull);
  CHECK(c.rung == Rung::kShiftedPlan);
  const double hover = 800 * 9.81 / 4;
  int steps = 0;
  for (; steps < 4000 && !g_core.finished(); ++steps, ++k) {
    const app::CoreCommand s = stepLoop(g_core, plant, k);
    CHECK(s.rung != Rung::kOpenLoopDescent);
    if (s.control.fallback) {
      // A fallback is the last plan's input, not the hover trim the controller keeps for
      // when no plan is left (the core descends long before).
      CHECK_FALSE(s.force_n.isApprox(Eigen::Vector4d::Constant(hover)));
      CHECK(s.control.consecutive_fallbacks <= 21);
    }
  }
  CHECK(g_core.finished());
  CHECK(plant.x(2) == 0.0);
}

TEST_CASE("ladder: NaN states are flown on the shifted plan, then open loop, then recovered",
          "[core][failsafe]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  Eigen::Matrix<double, 12, 1> bad = plant.x;
  bad(4) = NAN;
  // 0.2 s of NaN: the shifted plan; then valid states: back to nominal.
  for (int i = 0; i < 2; ++i, ++k) {
    app::StateSample s = sampleOf(bad, k);
    const app::CoreCommand c = stepLoop(g_core, plant, k, &s);
    CHECK(c.rung == Rung::kShiftedPlan);
    CHECK(c.control.input_rejected);
  }
  CHECK(stepLoop(g_core, plant, k++).rung == Rung::kNominal);
  CHECK(g_core.counters().invalid_states == 2);
  // NaN for 1 s: after 0.3 s without a valid state the descent is open loop, level, < m g.
  int first_open = -1;
  for (int i = 0; i < 10; ++i, ++k) {
    app::StateSample s = sampleOf(bad, k);
    const app::CoreCommand c = stepLoop(g_core, plant, k, &s);
    if (c.rung == Rung::kOpenLoopDescent && first_open < 0) {
      first_open = i;
      CHECK(c.force_n.sum() < 800 * 9.81);  // the descent law on the dead reckoning: sinking
    }
  }
  CHECK(first_open == 3);  // the fourth NaN state: 0.4 s after the last valid one (> 0.3 s)
  // Valid states again: the descent goes on, closed loop (the route is not resumed).
  const app::CoreCommand c = stepLoop(g_core, plant, k++);
  CHECK(c.rung == Rung::kDescent);
  flyTo(g_core, plant, k, k + 3000);
  CHECK(g_core.finished());
  CHECK(plant.x(2) == 0.0);
}

TEST_CASE("ladder: stale states on the core's clock, a short gap resumes, a long one descends",
          "[core][failsafe]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  const std::uint64_t last_us = static_cast<std::uint64_t>((k - 1) * kPeriodUs);
  app::CoreCommand c;
  // Ticks every 10 ms: nothing until 0.3 s without a state.
  int first_us = -1;
  for (int ms = 10; ms <= 1000; ms += 10) {
    if (g_core.onTick(last_us + static_cast<std::uint64_t>(ms) * 1000, c) && first_us < 0) {
      first_us = ms;
      CHECK(c.rung == Rung::kOpenLoopDescent);
      CHECK(c.from_tick);
      CHECK(c.force_n.sum() < 800 * 9.81);
    }
  }
  CHECK(first_us == 300);
  // States back after 1 s (< 2 s; a paused source goes on with its next state): the route is
  // flown again.
  c = app::CoreCommand{};
  REQUIRE(g_core.onState(sampleOf(plant.x, k), last_us + 1000000 + kPeriodUs, c));
  CHECK(c.rung == Rung::kNominal);
  CHECK(g_core.counters().stale_recoveries == 1);
  ++k;
  // A 3 s gap: the states that come back are flown by the closed-loop descent.
  const std::uint64_t t1 = last_us + 1100000;
  for (int ms = 10; ms <= 3000; ms += 10)
    static_cast<void>(g_core.onTick(t1 + static_cast<std::uint64_t>(ms) * 1000, c));
  REQUIRE(g_core.onState(sampleOf(plant.x, k), t1 + 3010000, c));
  CHECK(c.rung == Rung::kDescent);
  CHECK(g_core.counters().stale_entries == 2);
  CHECK(g_core.counters().stale_recoveries == 1);
}

TEST_CASE("ladder: a long gap ended by a repeated state still descends", "[core][failsafe]") {
  // A lockstep source paused for 3 s asks again for the state it was waiting on: the repeat
  // shows the link is back, but the gap is measured from the last fresh state.
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  const std::uint64_t last_us = static_cast<std::uint64_t>((k - 1) * kPeriodUs);
  const app::StateSample last_state = sampleOf(plant.x, k - 1);
  const auto recoveries_before = g_core.counters().stale_recoveries;
  app::CoreCommand c;
  for (int ms = 10; ms <= 3000; ms += 10)
    static_cast<void>(g_core.onTick(last_us + static_cast<std::uint64_t>(ms) * 1000, c));
  CHECK(c.rung == Rung::kOpenLoopDescent);
  REQUIRE(g_core.onState(last_state, last_us + 3010000, c));
  CHECK(g_core.lastVerdict() == app::IntakeVerdict::kRepeat);
  // The repeat after a silence is a link back, not a frozen stream: answered as that state's
  // (a lockstep source and its recorder match the answer by its state time).
  CHECK(c.state_utime == last_state.utime_us);
  CHECK_FALSE(c.from_tick);
  REQUIRE(g_core.onState(sampleOf(plant.x, k), last_us + 3020000, c));
  CHECK(c.rung == Rung::kDescent);
  CHECK(g_core.counters().stale_recoveries == recoveries_before);
}

namespace {

/// The three-stop route with its cruise at `altitude_m`.
route::RouteDescription threeStopsAt(double altitude_m) {
  route::RouteDescription d = threeStops();
  d.limits.cruise_altitude_m = altitude_m;
  return d;
}

/// `count` states with a NaN velocity from step k on (after 0.3 s of them the open loop; the
/// valid states after it are flown by the closed-loop descent). Returns the next step.
std::int64_t nanStatesFor(app::FlightCore<double>& core, GroundPlant& plant, std::int64_t k,
                          int count) {
  Eigen::Matrix<double, 12, 1> bad = plant.x;
  bad(4) = NAN;
  for (int i = 0; i < count; ++i, ++k) {
    app::StateSample s = sampleOf(bad, k);
    stepLoop(core, plant, k, &s);
  }
  return k;
}

/// Watches a flight for the one outcome that must never happen: the motors stopped while the
/// plant's vehicle is above 1 m.
struct DisarmWatch {
  double highest_disarm_m = -1;
  void see(const app::CoreCommand& c, const GroundPlant& plant) {
    if (!c.armed && c.throttle_mask == 0 && c.phase == Phase::kDisarmed && plant.x(2) > 1.0)
      highest_disarm_m = std::max(highest_disarm_m, plant.x(2));
  }
};

}  // namespace

TEST_CASE("evidence: zero states of a new run in the air are no restart", "[core][evidence]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  REQUIRE(plant.x(2) > 50);
  const auto restarts_before = g_core.counters().restarts;
  const auto other_run_before = g_core.intakeCounters().other_run;
  // Each period the real state and a state of zeros (on the ground, at rest) of another run.
  double lowest_force_n = 1e9;
  for (int i = 0; i < 50; ++i, ++k) {
    const app::CoreCommand c = stepLoop(g_core, plant, k);
    lowest_force_n = std::min(lowest_force_n, c.force_n.sum());
    app::CoreCommand forged;
    static_cast<void>(g_core.onState(sampleOf(Eigen::Matrix<double, 12, 1>::Zero(), k, /*boot=*/2),
                                     static_cast<std::uint64_t>(k * kPeriodUs + 50000), forged));
  }
  CHECK(g_core.counters().restarts == restarts_before);
  CHECK(g_core.intakeCounters().other_run >= other_run_before + 50);
  CHECK(g_core.phase() == Phase::kFlying);
  CHECK(g_core.rung() == Rung::kNominal);
  CHECK(lowest_force_n > 0.5 * 800 * 9.81);
  CHECK(plant.x(2) > 50);
}

TEST_CASE("evidence: one state on the ground in the descent is no landing", "[core][evidence]") {
  load(g_core, config());
  GroundPlant plant;
  DisarmWatch watch;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  const auto landings_before = g_core.counters().failsafe_landings;
  k = nanStatesFor(g_core, plant, k, 4);
  REQUIRE(stepLoop(g_core, plant, k++).rung == Rung::kDescent);
  while (plant.x(2) > 55) watch.see(stepLoop(g_core, plant, k++), plant);
  // One state at 0.2 m, at rest: what a single bad navigation solution says.
  Eigen::Matrix<double, 12, 1> low = plant.x;
  low(2) = 0.2;
  low.segment<3>(3).setZero();
  app::StateSample s = sampleOf(low, k);
  const auto rejected_before = g_core.navCounters().rejected;
  const app::CoreCommand c = stepLoop(g_core, plant, k++, &s);
  CHECK(c.rung == Rung::kDescent);
  CHECK(g_core.phase() == Phase::kFlying);
  CHECK(g_core.navCounters().rejected == rejected_before + 1);  // the gate runs on every rung
  // The descent lands for real, and disarms only there.
  std::int64_t landed_k = -1;
  for (; k < 3000 && !g_core.finished(); ++k) {
    const app::CoreCommand d = stepLoop(g_core, plant, k);
    watch.see(d, plant);
    if (d.phase == Phase::kLanded && landed_k < 0) landed_k = k;
  }
  CHECK(g_core.finished());
  CHECK(plant.x(2) == 0.0);
  CHECK(watch.highest_disarm_m < 0);
  CHECK(g_core.counters().failsafe_landings == landings_before + 1);
}

TEST_CASE("evidence: a landing needs consecutive states on the ground, and keeps them",
          "[core][evidence]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  const auto landings_before = g_core.counters().failsafe_landings;
  k = nanStatesFor(g_core, plant, k, 4);
  // The descent to the ground: the first state on it is not yet the landing.
  int ground_states_before_landing = 0;
  for (; k < 3000 && g_core.phase() == Phase::kFlying; ++k) {
    stepLoop(g_core, plant, k);
    if (plant.x(2) == 0.0 && g_core.phase() == Phase::kFlying) ++ground_states_before_landing;
  }
  REQUIRE(g_core.phase() == Phase::kLanded);
  CHECK(ground_states_before_landing >= 1);
  const auto liftoffs_before = g_core.counters().liftoffs_in_landed;
  // While landed, one state 20 m up (the landing was wrong after all): the descent again.
  Eigen::Matrix<double, 12, 1> up = plant.x;
  up(2) = 20;
  app::StateSample s = sampleOf(up, k);
  const app::CoreCommand c = stepLoop(g_core, plant, k++, &s);
  CHECK(c.rung == Rung::kDescent);
  CHECK(c.phase == Phase::kFlying);
  CHECK(g_core.counters().liftoffs_in_landed == liftoffs_before + 1);
  k = flyTo(g_core, plant, k, k + 100);
  CHECK(g_core.finished());
  CHECK(g_core.counters().failsafe_landings == landings_before + 2);
}

TEST_CASE("evidence: on the ground is at the touchdown height or below, at rest",
          "[core][evidence]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  k = nanStatesFor(g_core, plant, k, 4);
  for (; k < 3000 && g_core.phase() == Phase::kFlying; ++k) stepLoop(g_core, plant, k);
  REQUIRE(g_core.phase() == Phase::kLanded);
  const auto liftoffs_before = g_core.counters().liftoffs_in_landed;
  // Exactly at the height, at rest: still on the ground.
  Eigen::Matrix<double, 12, 1> at = plant.x;
  at(2) = g_core.config().touchdown_height_m;
  app::StateSample s = sampleOf(at, k);
  CHECK(stepLoop(g_core, plant, k++, &s).phase == Phase::kLanded);
  CHECK(g_core.counters().liftoffs_in_landed == liftoffs_before);
  // A centimetre above it: off the ground.
  at(2) += 0.01;
  s = sampleOf(at, k);
  CHECK(stepLoop(g_core, plant, k++, &s).phase == Phase::kFlying);
  CHECK(g_core.counters().liftoffs_in_landed == liftoffs_before + 1);
}

TEST_CASE("evidence: a frozen state stream is stale", "[core][evidence]") {
  load(g_core, config());
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 400);
  const app::StateSample frozen = sampleOf(plant.x, k - 1);
  const auto frozen_before = g_core.counters().frozen_entries;
  const std::uint64_t last_us = static_cast<std::uint64_t>((k - 1) * kPeriodUs);
  // The last state again every 100 ms for 60 s; the core's clock ticks every 10 ms.
  app::CoreCommand c, answer;
  int first_stale_ms = -1, nominal_answers_after_2_s = 0;
  for (int ms = 10; ms <= 60000; ms += 10) {
    const std::uint64_t now = last_us + static_cast<std::uint64_t>(ms) * 1000;
    if (g_core.onTick(now, c) && first_stale_ms < 0) first_stale_ms = ms;
    if (ms % 100 == 0) {
      REQUIRE(g_core.onState(frozen, now, answer));
      if (ms > 2000 && answer.rung == Rung::kNominal) ++nominal_answers_after_2_s;
    }
  }
  CHECK(first_stale_ms == 1400);  // repeats from 0.1 s, frozen 1 s later, stale 0.3 s after
  CHECK(nominal_answers_after_2_s == 0);
  CHECK(g_core.counters().frozen_entries == frozen_before + 1);
  CHECK(g_core.rung() == Rung::kOpenLoopDescent);
  CHECK(g_core.phase() == Phase::kFlying);  // never disarmed without evidence of the ground
}

TEST_CASE("evidence: states stop at 300 m: the open loop lands softly and never disarms",
          "[core][evidence]") {
  g_core.powerOnReset();
  g_core.configure({});
  REQUIRE(g_core.loadRoute(threeStopsAt(300), config(), 2.0) == app::RouteLoad::kOk);
  GroundPlant plant;
  const auto overruns_before = g_core.counters().open_loop_overruns;
  std::int64_t k = 0;
  for (; k < 2000 && plant.x(2) < 299; ++k) stepLoop(g_core, plant, k);
  REQUIRE(plant.x(2) >= 299);
  // No state ever again: the core's clock alone, every 10 ms; its commands onto the plant
  // every 100 ms.
  const std::uint64_t last_us = static_cast<std::uint64_t>((k - 1) * kPeriodUs);
  app::CoreCommand c;
  Eigen::Vector4d force_n = g_core.lastCommand().force_n;
  double impact_down_mps = -1, impact_across_mps = -1;
  DisarmWatch watch;
  bool disarmed = false;
  for (int ms = 10; ms <= 600000 && impact_down_mps < 0; ms += 10) {
    if (g_core.onTick(last_us + static_cast<std::uint64_t>(ms) * 1000, c)) {
      force_n = c.force_n;
      watch.see(c, plant);
      disarmed = disarmed || c.phase == Phase::kDisarmed;
    }
    if (ms % 100 == 0) {
      const Eigen::Matrix<double, 12, 1> before = plant.x;
      plant.step(force_n);
      if (plant.x(2) == 0.0) {
        impact_down_mps = -before(5);
        impact_across_mps = before.segment<2>(3).norm();
      }
    }
  }
  std::printf("open loop from 300 m: contact at %.2f m/s down, %.2f m/s across\n", impact_down_mps,
              impact_across_mps);
  REQUIRE(impact_down_mps >= 0);
  CHECK(impact_down_mps < 3.0);
  CHECK(impact_across_mps < 1.5);
  CHECK_FALSE(disarmed);
  CHECK(watch.highest_disarm_m < 0);
  CHECK(g_core.counters().open_loop_overruns == overruns_before + 1);
  CHECK(g_core.rung() == Rung::kOpenLoopDescent);
}

TEST_CASE("a computer reset in flight rejoins at the run's mission time with the ESCs running",
          "[core][rejoin]") {
  // The flight to step 400 (40 s, in the cruise) on one core: what the vehicle is doing when
  // a second one, just powered on after a reset, gets its first state.
  load(g_core, config());
  GroundPlant plant;
  const std::int64_t k_reset = 400;
  REQUIRE(flyTo(g_core, plant, 0, k_reset) == k_reset);
  REQUIRE(plant.x(2) > 30);  // airborne
  const app::CoreCommand before = stepLoop(g_core, plant, k_reset);
  REQUIRE(before.armed);

  static app::FlightCore<double> rejoined;
  SECTION("told it was reset: it flies on at once, at the plan's time") {
    load(rejoined, config());
    rejoined.rejoinAfterReset(0);
    app::CoreCommand c;
    REQUIRE(rejoined.onState(sampleOf(plant.x, k_reset + 1), 0, c));
    CHECK(c.phase == Phase::kFlying);
    CHECK(c.rung == Rung::kNominal);
    CHECK(c.armed);  // every frame carries throttle: no arming sequence in the air
    CHECK(c.throttle_mask == 0xF);
    CHECK(c.t_s == Approx((k_reset + 1) * 0.1));  // the run's clock, not this computer's
    // About the force the undisturbed core asks for (within 15 % of the vehicle's weight).
    CHECK(std::fabs(c.force_n.sum() - before.force_n.sum()) < 0.15 * 800 * 9.81);
    plant.step(c.force_n);
    // And it flies the rest of the route to its landing.
    std::int64_t k = k_reset + 2;
    for (; k < 6000 && !rejoined.finished(); ++k) {
      REQUIRE(rejoined.onState(sampleOf(plant.x, k), static_cast<std::uint64_t>(k * kPeriodUs), c));
      plant.step(c.force_n);
    }
    CHECK(rejoined.missionComplete());
    CHECK(rejoined.counters().fallbacks == 0);
  }
  SECTION("not told: it starts a flight of its own, with stop frames to arm (the defect)") {
    load(rejoined, config());
    app::CoreCommand c;
    REQUIRE(rejoined.onState(sampleOf(plant.x, k_reset + 1), 0, c));
    CHECK_FALSE(c.armed);
    CHECK(c.force_n.isZero());
    CHECK(c.t_s == 0.0);
  }
}

TEST_CASE("a cap of no solver passes is taken as one: the flight is the one-pass flight",
          "[core][failsafe]") {
  // The controller raises max_iterations to 1: a configuration that would let every step fall
  // back (no pass, no solution) flies as the one-pass controller does, step for step.
  GroundPlant one_pass;
  load(g_core, config(/*max_iterations=*/1));
  flyTo(g_core, one_pass, 0, 300);
  REQUIRE(g_core.rung() == Rung::kNominal);
  for (const int cap : {0, -3}) {
    GroundPlant plant;
    load(g_core, config(cap));
    flyTo(g_core, plant, 0, 300);
    INFO("max_iterations " << cap);
    CHECK(g_core.controller().config().max_iterations == 1);
    CHECK(g_core.rung() == Rung::kNominal);
    CHECK(plant.x == one_pass.x);
  }
}

TEST_CASE("a selector's verdict descends a flight once, from the next state, and only in flight",
          "[core][failsafe]") {
  load(g_core, config());
  GroundPlant plant;
  // Before the first state the core is ready, not flying: a verdict then waits for the flight,
  // and the first state flies the descent from the ground (it takes no route with it).
  std::int64_t k = flyTo(g_core, plant, 0, 200);  // climbing
  REQUIRE(g_core.phase() == app::Phase::kFlying);
  REQUIRE(g_core.rung() == Rung::kNominal);
  g_core.descendOnVerdict();
  CHECK(g_core.rung() == Rung::kNominal);  // nothing before the next state
  stepLoop(g_core, plant, k++);
  CHECK(g_core.rung() == Rung::kDescent);
  CHECK(g_core.counters().descent_verdicts == 1);
  // A second verdict in the descent changes nothing and is not counted again.
  g_core.descendOnVerdict();
  stepLoop(g_core, plant, k++);
  CHECK(g_core.rung() == Rung::kDescent);
  CHECK(g_core.counters().descent_verdicts == 1);
}

TEST_CASE(
    "landed with nobody talking, the core's clock disarms; telemetry outside a flight "
    "is ignored",
    "[core][failsafe]") {
  // Without a route, and with one before any state: no flight, the clock sends nothing,
  // telemetry and motor reports are not judged (nothing was commanded).
  app::CoreCommand c;
  g_core.powerOnReset();
  REQUIRE(g_core.phase() == app::Phase::kNoRoute);
  const std::uint32_t stale_before = g_core.counters().stale_telemetry;  // of earlier flights
  CHECK_FALSE(g_core.onTick(10'000'000, c));
  g_core.onTelemetry(0, 0);
  load(g_core, config());
  REQUIRE(g_core.phase() == app::Phase::kReady);
  CHECK_FALSE(g_core.onTick(10'000'000, c));
  g_core.onTelemetry(0, 0);
  g_core.onMotorTelemetry(0, app::MotorTelemetry{});
  CHECK(g_core.counters().stale_telemetry == stale_before);
  CHECK(g_core.lostMotor() == app::MotorMonitor::kNone);
  GroundPlant plant;
  std::int64_t k = flyTo(g_core, plant, 0, 10);
  REQUIRE(g_core.phase() == app::Phase::kFlying);
  // Telemetry of another command than the last: counted as stale, not judged.
  g_core.onTelemetry(12345, 0);
  CHECK(g_core.counters().stale_telemetry == stale_before + 1);
  g_core.onMotorTelemetry(12345, app::MotorTelemetry{});
  CHECK(g_core.lostMotor() == app::MotorMonitor::kNone);
  // Flown to the landing at the last stop.
  for (; k < 6000 && g_core.phase() != app::Phase::kLanded; ++k) stepLoop(g_core, plant, k);
  REQUIRE(g_core.phase() == app::Phase::kLanded);
  // States stop: idle frames on the core's clock until ground_disarm_s, then disarmed for good.
  const std::uint64_t last_us = static_cast<std::uint64_t>((k - 1) * kPeriodUs);
  const auto after = [&](double s) { return last_us + static_cast<std::uint64_t>(s * 1e6); };
  const double disarm_s = g_core.config().ground_disarm_s;
  REQUIRE(g_core.onTick(after(disarm_s - 1), c));
  CHECK(c.from_tick);
  CHECK(g_core.phase() == app::Phase::kLanded);
  REQUIRE(g_core.onTick(after(disarm_s + 0.5), c));
  CHECK(g_core.phase() == app::Phase::kDisarmed);
  CHECK(c.rung == Rung::kDisarmed);
  CHECK_FALSE(g_core.onTick(after(disarm_s + 1), c));  // disarmed: the clock sends nothing more
}
