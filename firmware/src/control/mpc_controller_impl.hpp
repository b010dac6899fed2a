#pragma once
// Definitions of MpcController<Scalar>; included by one translation unit per scalar type.

#include <cmath>
#include <limits>

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/route/path_frame.hpp"
#include "airtube/firmware/units.hpp"

namespace airtube::control {

namespace detail {
/// Bounds on the measured state that the boundary accepts: beyond these the estimate is broken.
constexpr double kMaxPositionM = 1e7;
constexpr double kMaxSpeedMps = 1e3;
constexpr double kMaxAngleRad = 10.0;
constexpr double kMaxRateRadps = 100.0;

[[nodiscard]] inline bool finiteNonNegative(double v) {
  return std::isfinite(v) && v >= 0;
}

/// The tube's three position rows at one stage, as unit directions (rows of the matrix): the
/// path's normal, binormal and tangent at the reference velocity, or east, north, up where it
/// has none. `moving` says which. In the controller's precision: a float board computes the
/// frame with its FPU (route::travelFrameIn: the plan's formulas), not in software double.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> tubeDirections(const Eigen::Matrix<Scalar, 3, 1>& ref_velocity_mps,
                                           bool& moving) {
  route::Direction3<Scalar> t, n, b;
  moving = route::travelFrameIn<Scalar>(
      {ref_velocity_mps.x(), ref_velocity_mps.y(), ref_velocity_mps.z()}, t, n, b);
  Eigen::Matrix<Scalar, 3, 3> rows;
  rows << n.x, n.y, n.z, b.x, b.y, b.z, t.x, t.y, t.z;
  return rows;
}
}  // namespace detail

template <typename Scalar>
SetupError MpcController<Scalar>::setup(const model::VehicleParams<double>& params,
                                        const MpcConfig& config) {
  ready_ = false;
  if (!params.isValid()) return SetupError::kBadParams;
  const MpcWeights& w = config.weights;
  if (!detail::finiteNonNegative(w.q_position) || !detail::finiteNonNegative(w.q_velocity) ||
      !detail::finiteNonNegative(w.q_attitude) || !detail::finiteNonNegative(w.q_rate) ||
      !detail::finiteNonNegative(w.pull_to_last) || !std::isfinite(w.r_force) || !(w.r_force > 0)) {
    return SetupError::kBadWeights;
  }
  if (!std::isfinite(config.tube_radius_m) ||
      !(config.tube_radius_m > params.vehicle_width_m / 2) ||
      !(config.weights.tube_weight_per_m > 0) || !(config.attitude_weight_per_rad > 0) ||
      !(config.weights.terminal_weight_per_m > 0) || std::isnan(config.attitude_limit_deg)) {
    return SetupError::kBadTube;
  }
  if (!std::isfinite(config.ts_s) || !(config.ts_s > 0)) return SetupError::kBadPeriod;
  if (config.tube_frame != TubeFrame::kWorld && config.tube_frame != TubeFrame::kPath) {
    return SetupError::kBadTube;
  }
  config_ = config;
  if (config.controller == ControllerKind::kContouring) {
    // Progress is the controller's decision: being behind or ahead of a clock is not leaving
    // the tube, so the tube is the path's own.
    config_.tube_frame = TubeFrame::kPath;
    // The corners where the climb meets the cruise and the cruise meets the descent are rounded
    // within half the tube's box (progress_path.hpp), the other half left to the tracking.
    ProgressConfig progress = config.progress;
    const double box_half_m = config.tube_radius_m - params.vehicle_width_m / 2;
    if (box_half_m > 0) progress.limits.blend_deviation_m = 0.5 * box_half_m;
    if (!progress_.setup(progress, config.ts_s, params.mass_kg, params.gravity_mps2)) {
      return SetupError::kBadProgress;
    }
  } else if (config.controller != ControllerKind::kTracking) {
    return SetupError::kBadProgress;
  }
  if (config_.max_iterations < 1) config_.max_iterations = 1;
  if (config_.max_consecutive_fallbacks < 0) config_.max_consecutive_fallbacks = 0;
  params_ = params;
  hover_n_ = model::hoverForces(params);
  inverse_mixer_ = model::inverseMixerMatrix(params).template cast<Scalar>();

  const auto lin = model::discretize(model::continuousLinearModel(params), config.ts_s,
                                     model::Discretization::kForwardEuler);
  model_ = lin;
  qp_.setUnconstrained();  // in place: no 23 KB temporary on the stack
  qp_.a = lin.a.template cast<Scalar>();
  qp_.b = lin.b.template cast<Scalar>();
  for (int k = 0; k < kHorizon; ++k) qp_.c.col(k) = lin.c.template cast<Scalar>();

  q_diag_.setZero();
  q_diag_.template head<3>().setConstant(Scalar(w.q_position));
  // Contouring: the velocity error weighs more (ProgressConfig::velocity_weight_scale).
  const double q_velocity =
      w.q_velocity * (contouring() ? config.progress.velocity_weight_scale : 1.0);
  q_diag_.template segment<3>(3).setConstant(Scalar(q_velocity));
  q_diag_.template segment<3>(6).setConstant(Scalar(w.q_attitude));
  q_diag_.template segment<3>(9).setConstant(Scalar(w.q_rate));
  Eigen::Matrix<Scalar, 12, 1> hessian_diag = q_diag_;
  // The pull toward the last point adds its weight to the position Hessian of stages 1..N-1;
  // the terminal stage is the last point itself.
  hessian_diag.template head<3>().array() += Scalar(w.pull_to_last);
  qp_.q_weight = hessian_diag.asDiagonal();
  qp_.p_terminal = q_diag_.asDiagonal();
  qp_.r_weight = Scalar(w.r_force) * Eigen::Matrix<Scalar, 4, 4>::Identity();
  qp_.s_cross.setZero();
  const Scalar r_lin = w.r_on_deviation ? -Scalar(w.r_force) * Scalar(hover_n_(0)) : Scalar(0);
  qp_.r_linear.setConstant(r_lin);
  qp_.u_lower.setConstant(Scalar(params.motor_force_min_n));
  qp_.u_upper.setConstant(Scalar(params.motor_force_max_n));
  const int rows[5] = {model::kPosX, model::kPosY, model::kPosZ, model::kRoll, model::kPitch};
  for (int j = 0; j < 5; ++j) qp_.state_bound_index[j] = rows[j];
  if (config_.tube_frame == TubeFrame::kPath) {
    // The tube rows combine the three position states; buildQp sets their directions.
    for (int j = 0; j < 3; ++j) {
      qp_.state_bound_index[j] = model::kPosX;
      qp_.state_row_extra_index[j][0] = model::kPosY;
      qp_.state_row_extra_index[j][1] = model::kPosZ;
    }
  }
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar att =
      config.attitude_limit_deg > 0 ? Scalar(config.attitude_limit_deg * kPi / 180) : inf;
  for (int k = 0; k < kHorizon; ++k) {
    for (int j = 0; j < 3; ++j) qp_.x_soft_weight(j, k) = Scalar(config.weights.tube_weight_per_m);
    for (int j = 3; j < 5; ++j) {
      qp_.x_soft_weight(j, k) = Scalar(config.attitude_weight_per_rad);
      qp_.x_lower(j, k) = -att;
      qp_.x_upper(j, k) = att;
    }
  }
  if (w.terminal_position_equality) {
    for (int j = 0; j < 3; ++j) {
      qp_.x_soft_weight(j, kHorizon - 1) = Scalar(config.weights.terminal_weight_per_m);
    }
  }
  if (!solver_.setup(qp_)) return SetupError::kFactorFailed;
  reset();
  ready_ = true;
  return SetupError::kOk;
}

template <typename Scalar>
SetupError MpcController<Scalar>::prepareRoute(const route::RoutePlan& plan) {
  if (!contouring()) return SetupError::kOk;
  if (!ready_) return SetupError::kBadProgress;
  return progress_.preparePath(plan) ? SetupError::kOk : SetupError::kBadPath;
}

template <typename Scalar>
void MpcController<Scalar>::reset() {
  solver_.clearWarmStart();
  warm_ = false;
  plan_age_ = -1;
  consecutive_fallbacks_ = 0;
  holding_ = false;
  disturbance_.setZero();
  angular_disturbance_.setZero();
  have_prediction_ = false;
}

template <typename Scalar>
bool MpcController<Scalar>::stateAcceptable(const State& x, double t_s) const {
  return std::isfinite(t_s) && stateInRange(x);
}

template <typename Scalar>
void MpcController<Scalar>::buildQp(const State& x, double t_s, const route::RoutePlan& plan) {
  const Eigen::Vector3d origin = x.head<3>();
  State x_rel = x;
  x_rel.head<3>().setZero();
  qp_.x0 = x_rel.cast<Scalar>();
  // Reference window: N + 1 points of the plan, one period apart (or the hold point).
  auto& ref_vel = ref_velocity_;
  if (contouring() && !holding_) {
    // The progress decision's window (the plan's clock is not used).
    // Its status is reported with the solve's (progress_.lastStatus() in step).
    static_cast<void>(
        progress_.step(x.head<3>(), x.segment<3>(model::kVelX), t_s, ref_position_, ref_vel));
  } else {
    for (int k = 0; k <= kHorizon; ++k) {
      if (holding_) {
        ref_position_.col(k) = hold_point_;
        ref_vel.col(k).setZero();
      } else {
        const route::ReferenceSample s = plan.sample(t_s + k * config_.ts_s);
        ref_position_.col(k) << s.position_m.x, s.position_m.y, s.position_m.z;
        ref_vel.col(k) << s.velocity_mps.x, s.velocity_mps.y, s.velocity_mps.z;
      }
    }
  }
  const double half_m = config_.tube_radius_m - params_.vehicle_width_m / 2;
  const Eigen::Vector3d last_rel = ref_position_.col(kHorizon) - origin;
  const Scalar pull = Scalar(config_.weights.pull_to_last);
  qp_.q_linear.col(0).setZero();
  const bool path_frame = config_.tube_frame == TubeFrame::kPath;  // always when contouring
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= kHorizon; ++k) {
    const Eigen::Vector3d p_rel = ref_position_.col(k) - origin;
    auto q = qp_.q_linear.col(k);
    q.setZero();
    const bool equality = (k == kHorizon) && config_.weights.terminal_position_equality;
    const double half = equality ? 0.0 : half_m;
    for (int a = 0; a < 3; ++a) {
      q(a) = -q_diag_(a) * Scalar(p_rel(a));
      q(3 + a) = -q_diag_(3 + a) * Scalar(ref_vel(a, k));
      if (k < kHorizon) q(a) -= pull * Scalar(last_rel(a));
    }
    if (!path_frame) {
      // The world box: rows 0-2 bound the position itself.
      for (int a = 0; a < 3; ++a) {
        qp_.x_lower(a, k - 1) = Scalar(p_rel(a) - half);
        qp_.x_upper(a, k - 1) = Scalar(p_rel(a) + half);
      }
      continue;
    }
    // Rows 0-2 bound d' p for the stage's normal, binormal and tangent d: the displacement
    // from the reference point across the path is held in the box, the one along it is free.
    // Relative to the vehicle (within a horizon's reach), so in the controller's precision.
    bool moving = false;
    const Eigen::Matrix<Scalar, 3, 1>& p_rel_s = p_rel.template cast<Scalar>();  // a copy in float
    const Eigen::Matrix<Scalar, 3, 3> dirs =
        detail::tubeDirections<Scalar>(ref_vel.col(k).template cast<Scalar>(), moving);
    for (int j = 0; j < 3; ++j) {
      const Scalar centre = dirs.row(j).dot(p_rel_s);
      const Scalar row_half = Scalar((moving && j == 2 && !equality) ? inf : half);
      qp_.x_row_coeff.col((k - 1) * solver::kFlightStateBounds + j) = dirs.row(j).transpose();
      qp_.x_lower(j, k - 1) = centre - row_half;
      qp_.x_upper(j, k - 1) = centre + row_half;
    }
  }
}

template <typename Scalar>
ControlOutput MpcController<Scalar>::fallback(ControlOutput out) {
  out.fallback = true;
  ++consecutive_fallbacks_;
  if (plan_age_ >= 0) ++plan_age_;
  if (plan_age_ >= 0 && plan_age_ < kHorizon) {
    out.motor_force_n = plan_u_.col(plan_age_);
  } else {
    out.motor_force_n = hover_n_;
  }
  if (consecutive_fallbacks_ > config_.max_consecutive_fallbacks && !holding_) {
    holding_ = true;
    // Hold where the last plan put the vehicle now (or at the last reference if none).
    hold_point_ = plan_age_ >= 0 && plan_age_ <= kHorizon
                      ? Eigen::Vector3d(plan_position_.col(plan_age_))
                      : Eigen::Vector3d(ref_position_.col(0));
  }
  // A failed solve keeps the warm start it was given (the last optimal solve's, shifted on):
  // the failed iterate is a worse guess, and a cold start makes the next failure likelier.
  // (A rejected state never reached the solver: its statuses are still the last optimal ones.)
  if (warm_ && !out.input_rejected) solver_.restoreWarmStart();
  out.holding = holding_;
  out.consecutive_fallbacks = consecutive_fallbacks_;
  have_prediction_ = false;  // the state may be bad: no estimate from it
  return out;
}

template <typename Scalar>
ControlOutput MpcController<Scalar>::step(const State& x, double t_s,
                                          const route::RoutePlan& plan) {
  ControlOutput out;
  if (!ready_ || !stateAcceptable(x, t_s)) {
    out.status = solver::SolveStatus::kInvalidProblem;
    out.input_rejected = true;
    return fallback(out);
  }
  updateDisturbance(x);
  buildQp(x, t_s, plan);
  addFeedForward(plan);
  addOffsetFreeTargets();
  if (warm_) solver_.shiftWarmStart();
  solver::SolverSettings<Scalar> settings;
  settings.max_iterations = config_.max_iterations;
  if (contouring()) {
    out.progress_status = static_cast<std::uint8_t>(progress_.lastStatus());
    out.progress_iterations = progress_.lastStatus() == ProgressStatus::kSolved
                                  ? progress_.solver().info().iterations
                                  : 0;
  }
  out.status = solver_.solve(qp_, warm_, settings);
  reportSolve(out);
  if (out.status != solver::SolveStatus::kOptimal) return fallback(out);
  acceptSolution(x, out);
  return out;
}

template <typename Scalar>
void MpcController<Scalar>::updateDisturbance(const State& x) {
  // Disturbance estimate from what the model predicted for this state (the command applied was
  // the one returned last step). Positions are absolute here; the model is translation-invariant.
  // The prediction already holds the estimate, so its error is what the estimate misses: the
  // estimate integrates it (a first-order filter of the whole disturbance, which converges to
  // it; filtering the residual toward zero instead would settle at half of it).
  if (!have_prediction_ || !(config_.disturbance_gain > 0)) return;
  const Eigen::Vector3d residual_mps2 =
      (x.segment<3>(model::kVelX) - predicted_next_.segment<3>(model::kVelX)) / config_.ts_s;
  disturbance_ += config_.disturbance_gain * residual_mps2;
  // The same for the body rates: a torque the model does not know (motors of unequal thrust,
  // a centre of mass off the middle), as an angular acceleration, ten times slower: at the
  // full gain the noise of a navigation unit's rates came back as roll torque and the motors
  // oscillated until the working set filled.
  const Eigen::Vector3d residual_radps2 =
      (x.segment<3>(model::kRateP) - predicted_next_.segment<3>(model::kRateP)) / config_.ts_s;
  angular_disturbance_ += kAngularGainShare * config_.disturbance_gain * residual_radps2;
  angular_disturbance_ = angular_disturbance_.cwiseMax(-kMaxAngularDisturbanceRadps2)
                             .cwiseMin(kMaxAngularDisturbanceRadps2);
  disturbance_ =
      disturbance_.cwiseMax(-config_.disturbance_max_mps2).cwiseMin(config_.disturbance_max_mps2);
}

template <typename Scalar>
void MpcController<Scalar>::addFeedForward(const route::RoutePlan& plan) {
  // The drag feed-forward (PlanLimits: the drag per mass and the forecast wind the plan was made
  // for) at each stage's reference velocity, and the estimated disturbance for the rest.
  // In the controller's precision: velocities and accelerations, no absolute positions.
  using Vector3s = Eigen::Matrix<Scalar, 3, 1>;
  const route::PlanLimits& lim = plan.limits();
  const Vector3s wind(Scalar(lim.forecast_wind_east_mps), Scalar(lim.forecast_wind_north_mps),
                      Scalar(0));
  const Scalar drag_per_mass = Scalar(lim.drag_per_mass_1pm);
  const Scalar ts_s = Scalar(config_.ts_s);
  Vector3s c_velocity, disturbance, c_rate;
  for (int a = 0; a < 3; ++a) {
    c_velocity(a) = Scalar(model_.c(model::kVelX + a));
    disturbance(a) = Scalar(disturbance_(a));
    c_rate(a) = Scalar(model_.c(model::kRateP + a) + config_.ts_s * angular_disturbance_(a));
  }
  for (int k = 0; k < kHorizon; ++k) {
    const Vector3s air = ref_velocity_.col(k).template cast<Scalar>() - wind;
    drag_feedforward_.col(k) = -drag_per_mass * air.norm() * air;
    for (int a = 0; a < 3; ++a) {
      qp_.c(model::kVelX + a, k) =
          c_velocity(a) + ts_s * (disturbance(a) + drag_feedforward_(a, k));
      qp_.c(model::kRateP + a, k) = c_rate(a);
    }
  }
}

template <typename Scalar>
void MpcController<Scalar>::addOffsetFreeTargets() {
  // Offset-free targets: the weights pull the inputs toward the thrust that cancels the
  // vertical part of that extra acceleration and the attitude toward the tilt that cancels its
  // horizontal part (the linear model: dv1 = g pitch, dv2 = -g roll), instead of toward level
  // hover, so that a steady disturbance leaves no steady position error.
  // In the controller's precision (forces and accelerations).
  using Vector3s = Eigen::Matrix<Scalar, 3, 1>;
  using Vector4s = Eigen::Matrix<Scalar, 4, 1>;
  const MpcWeights& w = config_.weights;
  const Scalar g = Scalar(params_.gravity_mps2);
  // The torque that cancels the angular disturbance, shared by the motors through the mixer.
  const Vector3s trim_torque_nm(Scalar(-params_.jxx_kgm2 * angular_disturbance_(0)),
                                Scalar(-params_.jyy_kgm2 * angular_disturbance_(1)),
                                Scalar(-params_.jzz_kgm2 * angular_disturbance_(2)));
  const Vector3s disturbance = disturbance_.template cast<Scalar>();
  const Scalar hover_thrust_n = Scalar(4) * Scalar(hover_n_(0));
  const Scalar mass_kg = Scalar(params_.mass_kg);
  const Scalar r_force = Scalar(w.r_force);
  for (int k = 0; k < kHorizon; ++k) {
    const Vector3s extra = disturbance + drag_feedforward_.col(k);
    if (w.r_on_deviation) {
      const Scalar thrust_n = hover_thrust_n - mass_kg * extra(2);
      const Vector4s wrench(thrust_n, trim_torque_nm(0), trim_torque_nm(1), trim_torque_nm(2));
      const Vector4s trim_n = inverse_mixer_ * wrench;
      qp_.r_linear.col(k) = -r_force * trim_n;
    }
    auto q = qp_.q_linear.col(k + 1);
    q(model::kRoll) -= q_diag_(model::kRoll) * (extra(1) / g);
    q(model::kPitch) -= q_diag_(model::kPitch) * (-extra(0) / g);
  }
}

template <typename Scalar>
void MpcController<Scalar>::reportSolve(ControlOutput& out) const {
  const auto& info = solver_.info();
  out.iterations = info.iterations;
  out.working_set_size = info.working_set_size;
  out.active_state_bounds = info.active_state_bounds;
  out.saturated_soft = info.saturated_soft;
  out.max_soft_violation_m = double(info.max_soft_violation);
  out.kkt_max = double(info.kkt.stationarity);
  if (double(info.kkt.primal) > out.kkt_max) out.kkt_max = double(info.kkt.primal);
  if (double(info.kkt.complementarity) > out.kkt_max) {
    out.kkt_max = double(info.kkt.complementarity);
  }
}

template <typename Scalar>
void MpcController<Scalar>::acceptSolution(const State& x, ControlOutput& out) {
  const auto& z = solver_.solution();
  const Eigen::Vector3d origin = x.head<3>();
  for (int k = 0; k < kHorizon; ++k) plan_u_.col(k) = z.u.col(k).template cast<double>();
  for (int k = 0; k <= kHorizon; ++k) {
    plan_position_.col(k) = z.x.col(k).template head<3>().template cast<double>() + origin;
  }
  plan_age_ = 0;
  warm_ = true;
  consecutive_fallbacks_ = 0;
  // The solver's bounds are hard on the inputs; clamp only against rounding in float.
  out.motor_force_n =
      plan_u_.col(0).cwiseMax(params_.motor_force_min_n).cwiseMin(params_.motor_force_max_n);
  out.holding = holding_;
  out.consecutive_fallbacks = 0;
  predictNext(x, out.motor_force_n);
}

template <typename Scalar>
void MpcController<Scalar>::predictNext(const State& x, const Eigen::Vector4d& u) {
  predicted_next_ = model_.a * x + model_.b * u + model_.c;
  predicted_next_.segment<3>(3) +=
      config_.ts_s * (disturbance_ + drag_feedforward_.col(0).template cast<double>());
  predicted_next_.segment<3>(model::kRateP) += config_.ts_s * angular_disturbance_;
  have_prediction_ = true;
}

template <typename Scalar>
Eigen::Vector3d MpcController<Scalar>::predictedPosition(int k) const {
  return plan_position_.col(k);
}

}  // namespace airtube::control
