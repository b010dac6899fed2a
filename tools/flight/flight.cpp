#include "flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "airtube/firmware/esc/esc_commander.hpp"

namespace airtube::fly {

bool landedAt(const route::Point3& stop, const Eigen::Matrix<double, 12, 1>& x,
              const FlightOptions& options) {
  return route::landedAt(stop, {x(0), x(1), x(2)}, {x(3), x(4), x(5)},
                         options.landing_tolerance_m, options.landed_speed_mps);
}

FlightLog runFlight(const route::RoutePlan& plan, const FlightOptions& options, sim::Plant& plant,
                    control::MpcController<double>& controller, const ProgressFn& progress) {
  FlightLog log;
  const auto wall_start = std::chrono::steady_clock::now();
  sim::State x0 = sim::State::Zero();
  x0(0) = plan.stop(0).x;
  x0(1) = plan.stop(0).y;
  plant.reset(x0, 0.0);
  controller.reset();
  const double t_end = plan.durationS() + options.extra_time_s;
  const int max_steps = static_cast<int>(std::ceil(t_end / options.period_s));
  const route::Point3& last_stop = plan.stop(plan.numStops() - 1);
  const double last_landing_s = plan.landingTimeS(plan.numStops() - 1);
  log.steps.reserve(static_cast<std::size_t>(max_steps) + 1);
  esc::EscCommander commander;
  hil::EscBridgeModel escs(options.esc);
  sim::Wind wind(options.wind);
  int next_progress = 0;
  for (int k = 0; k <= max_steps; ++k) {
    StepRecord rec;
    rec.t_s = k * options.period_s;
    rec.x = plant.state();
    const route::ReferenceSample ref = plan.sample(rec.t_s);
    rec.ref_position_m = Eigen::Vector3d(ref.position_m.x, ref.position_m.y, ref.position_m.z);
    rec.ref_velocity_mps =
        Eigen::Vector3d(ref.velocity_mps.x, ref.velocity_mps.y, ref.velocity_mps.z);
    rec.leg = ref.leg;
    if (rec.t_s >= last_landing_s && landedAt(last_stop, rec.x, options)) {
      // Landed: the last record is the state on the ground, with the motors' last command.
      rec.u_n = log.steps.empty() ? Eigen::Vector4d::Zero() : log.steps.back().u_n;
      log.steps.push_back(rec);
      log.completed = true;
      break;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const control::ControlOutput out = controller.step(rec.x, rec.t_s, plan);
    const auto t1 = std::chrono::steady_clock::now();
    rec.solve_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    rec.u_n = out.motor_force_n;
    if (options.esc_chain) {
      const esc::EscCommander::Frames frames = commander.command(out.motor_force_n, rec.t_s);
      escs.onFrames({frames.word[0], frames.word[1], frames.word[2], frames.word[3]}, rec.t_s);
      const std::array<double, 4> f = escs.advance(rec.t_s, options.period_s);
      rec.u_n = Eigen::Vector4d(f[0], f[1], f[2], f[3]);
    }
    rec.iterations = out.iterations;
    rec.status = static_cast<int>(out.status);
    rec.fallback = out.fallback;
    rec.holding = out.holding;
    rec.active_state_bounds = out.active_state_bounds;
    rec.predicted_soft_violation = out.max_soft_violation_m;
    if (options.wind.enabled()) plant.setExternalForce(wind.force(wind.next(options.period_s)));
    plant.advance(rec.u_n, options.period_s);
    log.steps.push_back(rec);
    if (progress && k >= next_progress) {
      progress(rec, plan.durationS());
      next_progress = k + std::max(1, static_cast<int>(plan.durationS() / options.period_s / 100));
    }
  }
  log.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return log;
}

}  // namespace airtube::fly
