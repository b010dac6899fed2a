#include "flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace airtube::fly {

namespace {

app::StateSample sampleOf(const sim::State& x, std::int64_t utime_us) {
  app::StateSample s;
  s.utime_us = utime_us;
  s.boot_id = 1;  // one run of the in-process plant
  for (int i = 0; i < 12; ++i) s.x[i] = x(i);
  return s;
}

}  // namespace

template <typename Scalar>
FlightLog runFlight(app::FlightCore<Scalar>& core, const FlightOptions& options, sim::Plant& plant,
                    const ProgressFn& progress) {
  FlightLog log;
  const route::RoutePlan& plan = core.plan();
  const auto wall_start = std::chrono::steady_clock::now();
  sim::State x0 = sim::State::Zero();
  x0(0) = plan.stop(0).x;
  x0(1) = plan.stop(0).y;
  plant.reset(x0, 0.0);
  plant.setAero(options.aero);
  // A contouring flight below the plan's speed (its time-energy weight) takes longer than the
  // plan: it is given the plan's time scaled by the speeds' ratio, and a quarter more.
  double time_scale = 1.0;
  if (core.controller().contouring()) {
    const double v_econ = core.controller().progress().economicSpeed();
    time_scale = v_econ > 0 ? std::max(1.0, plan.limits().cruise_speed_mps / v_econ) * 1.25 : 1.0;
  }
  const double t_end = plan.durationS() * time_scale + options.extra_time_s;
  const int max_steps = static_cast<int>(std::ceil(t_end / options.period_s));
  const auto period_us = static_cast<std::int64_t>(std::llround(options.period_s * 1e6));
  log.steps.reserve(static_cast<std::size_t>(max_steps) + 1);
  hil::EscBridgeModel escs(options.esc);
  sim::Wind wind(options.wind);
  int next_progress = 0;
  app::CoreCommand cmd;
  Eigen::Vector4d applied = Eigen::Vector4d::Zero();
  auto applyCommand = [&](const app::CoreCommand& c, double t_s) {
    if (!options.esc_chain) return c.force_n;
    escs.onFrames({c.dshot[0], c.dshot[1], c.dshot[2], c.dshot[3]}, t_s);
    const std::array<double, 4> f = escs.advance(t_s, options.period_s);
    if (c.telemetry_request) {
      std::uint8_t mask = 0;
      for (int i = 0; i < 4; ++i)
        mask = static_cast<std::uint8_t>(mask | (escs.esc(i).armed() ? 1u << i : 0u));
      core.onTelemetry(c.state_utime, mask);
    }
    return Eigen::Vector4d(f[0], f[1], f[2], f[3]);
  };
  // The navigation unit: the state the flight computer gets is its solution, valid latency_s
  // before the step's time (the plant is advanced to that instant, sampled, then on to the
  // step).
  sim::NavigationUnit nav(options.nav_grade, options.nav_seed);
  const double latency_s = nav.levels().latency_s;
  if (latency_s > 0 && std::string(plant.name()) == "linear") {
    throw std::invalid_argument(
        "the linear plant steps whole periods: a navigation latency needs "
        "the nonlinear plant");
  }
  log.nav_grade = sim::navGradeName(options.nav_grade);
  log.nav_latency_s = latency_s;
  sim::State nav_state = nav.measure(plant.state(), options.period_s);
  sim::State nav_error = nav_state - plant.state();  // against the truth at its validity time
  // The motors as built (motor_spread.hpp): what the plant gets of the forces applied.
  sim::MotorSpread motors(options.motors, model::VehicleParams<double>{});
  double t_plant_s = 0;  // the plant's time at the start of the period it is advanced over
  auto advancePlant = [&](const Eigen::Vector4d& applied_n) {
    Eigen::Vector4d u =
        options.motors.active() ? motors.apply(applied_n, options.period_s) : applied_n;
    if (options.stopped_motor > 0 && t_plant_s >= options.stop_at_s - 1e-9) {
      u(options.stopped_motor - 1) = 0;  // the fault: the motor gives no thrust
    }
    t_plant_s += options.period_s;
    if (options.wind.enabled()) plant.setWind(wind.next(options.period_s));
    nav_state = sim::advanceAndMeasure(plant, nav, u, options.period_s, nav_error);
  };
  std::mt19937_64 faults(options.fault_seed);
  std::uniform_real_distribution<double> drops(0.0, 1.0);
  int k = 0;
  for (; k <= max_steps; ++k) {
    StepRecord rec;
    rec.t_s = k * options.period_s;
    rec.x = plant.state();
    rec.drag_energy_j = plant.dragEnergyJ();
    const route::ReferenceSample ref = plan.sample(rec.t_s);
    rec.ref_position_m = Eigen::Vector3d(ref.position_m.x, ref.position_m.y, ref.position_m.z);
    rec.ref_velocity_mps =
        Eigen::Vector3d(ref.velocity_mps.x, ref.velocity_mps.y, ref.velocity_mps.z);
    rec.leg = ref.leg;
    // The transport's clock is the simulated one here: every state arrives on time, unless a
    // gap is injected, when only the core's own clock ticks.
    const auto now_us = static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(period_us);
    const bool lost = options.drop_rate > 0 && drops(faults) < options.drop_rate;
    const bool gap = (options.stale_from_s >= 0 && rec.t_s >= options.stale_from_s &&
                      rec.t_s < options.stale_from_s + options.stale_gap_s) ||
                     lost;
    rec.nav_x = nav_state;
    rec.nav_error = nav_error;
    if (options.nav_jump_from_s >= 0 && rec.t_s >= options.nav_jump_from_s &&
        rec.t_s < options.nav_jump_from_s + options.nav_jump_s) {
      rec.nav_x(0) += options.nav_jump_m;  // the fault: the solution jumps east
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool have = false;
    if (gap) {
      have = core.onTick(now_us, cmd);
    } else {
      have = core.onState(sampleOf(rec.nav_x, k * period_us), now_us, cmd);
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (core.controller().contouring()) {
      // The reference is the progress decision's, known once the core has stepped.
      rec.ref_position_m = core.controller().referencePosition(0);
      rec.ref_velocity_mps = core.controller().referenceVelocity(0);
      rec.leg = core.controller().progress().leg();
    }
    if (core.finished() && !gap) {
      // Disarmed: the last record is the state on the ground, with the motors' last forces.
      rec.u_n = applied;
      rec.rung = static_cast<int>(cmd.rung);
      rec.phase = static_cast<int>(cmd.phase);
      log.steps.push_back(rec);
      log.disarmed = true;
      log.completed = core.missionComplete();
      break;
    }
    if (have) applied = applyCommand(cmd, rec.t_s);
    // No command (a refused state): the ESCs hold their last one.
    rec.u_n = applied;
    rec.solve_us = cmd.solved ? std::chrono::duration<double, std::micro>(t1 - t0).count() : 0;
    rec.iterations = cmd.solved ? cmd.control.iterations : 0;
    rec.status = cmd.solved ? static_cast<int>(cmd.control.status) : 0;
    rec.fallback = cmd.control.fallback;
    rec.holding = cmd.rung == app::Rung::kPositionHold;
    rec.active_state_bounds = cmd.solved ? cmd.control.active_state_bounds : 0;
    rec.predicted_soft_violation = cmd.solved ? cmd.control.max_soft_violation_m : 0;
    rec.rung = static_cast<int>(cmd.rung);
    rec.phase = static_cast<int>(cmd.phase);
    advancePlant(rec.u_n);
    log.steps.push_back(rec);
    if (progress && k >= next_progress) {
      progress(rec, plan.durationS());
      next_progress = k + std::max(1, static_cast<int>(plan.durationS() / options.period_s / 100));
    }
  }
  if (log.disarmed && options.after_landing_s > 0) {
    // The vehicle after the disarm, in the same wind: it must stay where it is.
    const Eigen::Vector3d at = plant.state().head<3>();
    log.has_after_landing = true;
    const int after = static_cast<int>(std::ceil(options.after_landing_s / options.period_s));
    for (int j = 1; j <= after; ++j) {
      const auto now_us = static_cast<std::uint64_t>(k + j) * static_cast<std::uint64_t>(period_us);
      if (core.onState(sampleOf(nav_state, (k + j) * period_us), now_us, cmd)) {
        applied = applyCommand(cmd, (k + j) * options.period_s);
      }
      advancePlant(applied);
      const Eigen::Vector3d p = plant.state().head<3>();
      log.after_landing_max_distance_m =
          std::max(log.after_landing_max_distance_m, (p - at).head<2>().norm());
      log.after_landing_max_height_m = std::max(log.after_landing_max_height_m, p(2));
    }
  }
  log.contacts = plant.groundContacts();
  log.contacts_from_plant = true;
  log.nav_rejected = core.navCounters().rejected;
  log.nav_resyncs = core.navCounters().resyncs;
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return log;
}

template FlightLog runFlight<double>(app::FlightCore<double>&, const FlightOptions&, sim::Plant&,
                                     const ProgressFn&);
template FlightLog runFlight<float>(app::FlightCore<float>&, const FlightOptions&, sim::Plant&,
                                    const ProgressFn&);

}  // namespace airtube::fly
