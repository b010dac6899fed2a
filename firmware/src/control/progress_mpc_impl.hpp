#pragma once
// Definitions of ProgressMpc<Scalar>; included by one translation unit per scalar type.

#include <cmath>
#include <limits>

#include "airtube/firmware/control/progress_mpc.hpp"

namespace airtube::control {

namespace progress_detail {
/// A piece counts as flown when the window's start is this close to its end (m) ...
constexpr double kDoneM = 0.05;
/// ... and this slow (m/s).
constexpr double kDoneMps = 0.05;
/// L1 weight of the soft rows (per unit of violation): above any multiplier of the hard problem
/// at these weights, so the penalty is exact.
constexpr double kSoftWeight = 1e4;

inline Eigen::Vector3d toEigen(const route::Point3& p) {
  return {p.x, p.y, p.z};
}
}  // namespace progress_detail

template <typename Scalar>
bool ProgressMpc<Scalar>::setup(const ProgressConfig& config, double ts_s, double mass_kg,
                                double gravity_mps2) {
  ready_ = false;
  if (!progressConfigValid(config) || !std::isfinite(ts_s) || !(ts_s > 0) ||
      !std::isfinite(mass_kg) || !(mass_kg > 0) || !std::isfinite(gravity_mps2) ||
      !(gravity_mps2 > 0)) {
    return false;
  }
  config_ = config;
  ts_s_ = ts_s;
  mass_kg_ = mass_kg;
  gravity_mps2_ = gravity_mps2;
  v_economic_mps_ = economicSpeedMps(config, mass_kg, gravity_mps2, config.limits.speed_mps);
  qp_.setUnconstrained();
  const double t = ts_s;
  // Exact discretisation of sigma''' = j over one period (zero-order hold on the jerk).
  qp_.a << Scalar(1), Scalar(t), Scalar(t * t / 2), Scalar(0), Scalar(1), Scalar(t), Scalar(0),
      Scalar(0), Scalar(1);
  qp_.b << Scalar(t * t * t / 6), Scalar(t * t / 2), Scalar(t);
  qp_.q_weight.setZero();
  qp_.q_weight(1, 1) = Scalar(config.q_speed);
  qp_.q_weight(2, 2) = Scalar(config.q_accel);
  qp_.p_terminal = qp_.q_weight;
  qp_.r_weight(0, 0) = Scalar(config.r_jerk);
  qp_.u_lower.setConstant(Scalar(-config.limits.jerk_mps3));
  qp_.u_upper.setConstant(Scalar(config.limits.jerk_mps3));
  qp_.x_soft_weight.setConstant(Scalar(progress_detail::kSoftWeight));
  if (!solver_.setup(qp_)) return false;
  ready_ = true;
  restart(0);
  return true;
}

template <typename Scalar>
bool ProgressMpc<Scalar>::preparePath(const route::RoutePlan& plan) {
  // The route's own limits bound the comfort limits: the contouring flight is held to the same
  // numbers as the plan's profile, whatever the transport set.
  route::ProgressLimits limits = config_.limits;
  const route::PlanLimits& plan_limits = plan.limits();
  if (plan_limits.cruise_speed_mps > 0 && plan_limits.cruise_speed_mps < limits.speed_mps) {
    limits.speed_mps = plan_limits.cruise_speed_mps;
  }
  if (plan_limits.max_accel_mps2 > 0 &&
      plan_limits.max_accel_mps2 < limits.longitudinal_accel_mps2) {
    limits.longitudinal_accel_mps2 = plan_limits.max_accel_mps2;
  }
  if (plan_limits.vertical_accel_mps2 > 0 &&
      plan_limits.vertical_accel_mps2 < limits.vertical_accel_mps2) {
    limits.vertical_accel_mps2 = plan_limits.vertical_accel_mps2;
  }
  v_economic_mps_ = economicSpeedMps(config_, mass_kg_, gravity_mps2_, limits.speed_mps);
  const bool ok = path_.build(plan, limits, config_.decel_share * config_.reference_share);
  restart(0);
  return ok;
}

template <typename Scalar>
void ProgressMpc<Scalar>::restart(double depart_at_s) {
  piece_ = 0;
  sigma_ = speed_ = accel_ = 0;
  have_plan_ = false;
  warm_ = false;
  shifts_ = 0;
  departure_stop_ = 0;
  departure_s_ = depart_at_s;
  solver_.clearWarmStart();
  status_ = path_.numPieces() > 0 ? ProgressStatus::kWaiting : ProgressStatus::kNoPath;
}

template <typename Scalar>
void ProgressMpc<Scalar>::scheduleDeparture(int stop, double depart_at_s) {
  departure_stop_ = stop;
  departure_s_ = depart_at_s;
}

template <typename Scalar>
bool ProgressMpc<Scalar>::arrivingAt(int stop, double arrive_m) const {
  if (path_.numPieces() == 0) return false;
  const route::PathPiece& p = path_.piece(piece_);
  // A departure scheduled from `stop` means the vehicle has landed there already.
  if (departure_stop_ == stop) return false;
  if (p.end_stop == stop && sigma_ >= p.length_m - arrive_m) return true;
  // Moved on to the take-off from that stop, still waiting: no departure scheduled from it yet.
  return p.start_stop == stop && sigma_ <= 0 && speed_ <= 0;
}

template <typename Scalar>
void ProgressMpc<Scalar>::nextPiece() {
  if (piece_ + 1 >= path_.numPieces()) return;
  ++piece_;
  sigma_ = speed_ = accel_ = 0;
  have_plan_ = false;
  warm_ = false;
  solver_.clearWarmStart();
}

template <typename Scalar>
void ProgressMpc<Scalar>::fillWindow(Walker& walk,
                                     Eigen::Matrix<double, 3, kHorizon + 1>& position_m,
                                     Eigen::Matrix<double, 3, kHorizon + 1>& velocity_mps) const {
  const route::Point3& anchor = walk.anchor();
  const Eigen::Vector3d anchor_m(anchor.x, anchor.y, anchor.z);
  typename Walker::Vector3 position_rel = Walker::Vector3::Zero(), tangent = position_rel;
  for (int k = 0; k <= kHorizon; ++k) {
    walk.point(Scalar(plan_(0, k) - walk.anchorSigmaM()), position_rel, tangent);
    position_m.col(k) = anchor_m + position_rel.template cast<double>();
    velocity_mps.col(k) = (tangent * Scalar(plan_(1, k))).template cast<double>();
  }
}

template <typename Scalar>
ProgressStatus ProgressMpc<Scalar>::step(const Eigen::Vector3d& p_m, const Eigen::Vector3d& v_mps,
                                         double t_s,
                                         Eigen::Matrix<double, 3, kHorizon + 1>& position_m,
                                         Eigen::Matrix<double, 3, kHorizon + 1>& velocity_mps) {
  if (!ready_ || path_.numPieces() == 0) {
    status_ = ProgressStatus::kNoPath;
    return status_;
  }
  advanceWindowStart();
  const route::PathPiece& piece = path_.piece(piece_);
  // Every piece starts on the ground at a stop: at rest there, it waits for its departure.
  const bool at_start_on_ground = sigma_ <= 0 && speed_ <= 0;
  const bool released =
      !at_start_on_ground || (departure_stop_ == piece.start_stop && t_s >= departure_s_);
  const bool finished = piece_ + 1 == path_.numPieces() &&
                        sigma_ >= piece.length_m - progress_detail::kDoneM &&
                        speed_ <= progress_detail::kDoneMps;
  // The walk along the piece from the window's start: the path there and at every stage.
  Walker walk;
  if (!walk.begin(path_, piece_, sigma_)) {
    status_ = ProgressStatus::kNoPath;
    return status_;
  }
  if (!released || finished) {
    restWindow();
    fillWindow(walk, position_m, velocity_mps);
    status_ = finished ? ProgressStatus::kFinished : ProgressStatus::kWaiting;
    return status_;
  }
  // A window moved back to wait for the vehicle starts its walk again from where it now starts.
  if (waitForVehicle(walk, p_m, v_mps) && !walk.begin(path_, piece_, sigma_)) {
    status_ = ProgressStatus::kNoPath;
    return status_;
  }
  // The abscissa in the QP is relative to the window's start (x_0 has sigma 0), as the vehicle's
  // positions are relative to the vehicle: a leg is tens of kilometres, too many for float.
  qp_.x0 << Scalar(0), Scalar(speed_), Scalar(accel_);
  setStageLimits(piece, walk);
  solveAndDecide();
  fillWindow(walk, position_m, velocity_mps);
  return status_;
}

template <typename Scalar>
void ProgressMpc<Scalar>::advanceWindowStart() {
  // The start of this period's window: the last decision's next stage (the progress state is
  // the MPC's own, carried by its model), or where it rests.
  if (have_plan_) {
    sigma_ = plan_(0, 1);
    speed_ = plan_(1, 1) > 0 ? plan_(1, 1) : 0.0;
    accel_ = plan_(2, 1);
  }
  const route::PathPiece& piece = path_.piece(piece_);
  if (sigma_ > piece.length_m) sigma_ = piece.length_m;
  // A piece flown to its end at rest: on to the next one (a take-off waits for its departure).
  if (sigma_ >= piece.length_m - progress_detail::kDoneM && speed_ <= progress_detail::kDoneMps) {
    sigma_ = piece.length_m;
    speed_ = accel_ = 0;
    have_plan_ = false;
    if (piece_ + 1 < path_.numPieces()) nextPiece();
  }
}

template <typename Scalar>
void ProgressMpc<Scalar>::restWindow() {
  plan_.row(0).setConstant(sigma_);
  plan_.row(1).setZero();
  plan_.row(2).setZero();
  have_plan_ = false;
}

template <typename Scalar>
bool ProgressMpc<Scalar>::waitForVehicle(Walker& walk, const Eigen::Vector3d& p_m,
                                         const Eigen::Vector3d& v_mps) {
  // The vehicle's own progress: its projection on the path's tangent at the window's start (the
  // walk's anchor). A window more than max_lead_m ahead of it waits for it.
  typename Walker::Vector3 at_start = Walker::Vector3::Zero(), tangent_s = at_start;
  walk.point(Scalar(0), at_start, tangent_s);
  const Eigen::Vector3d tangent = tangent_s.template cast<double>();
  const double sigma_vehicle = sigma_ + tangent.dot(p_m - progress_detail::toEigen(walk.anchor()));
  if (!(sigma_ > sigma_vehicle + config_.max_lead_m)) return false;
  sigma_ = sigma_vehicle + config_.max_lead_m > 0 ? sigma_vehicle + config_.max_lead_m : 0.0;
  const double along = tangent.dot(v_mps);
  if (speed_ > along) speed_ = along > 0 ? along : 0.0;
  if (accel_ > 0) accel_ = 0;
  return true;
}

template <typename Scalar>
void ProgressMpc<Scalar>::setStageLimits(const route::PathPiece& piece, Walker& walk) {
  // Each stage's limits where the last decision put it (its prediction, shifted), or where the
  // present speed would take it; in the QP's precision, relative to the window's start.
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar ahead_m = Scalar(piece.length_m - sigma_);
  const Scalar decel_share = Scalar(config_.decel_share);
  const Scalar ramp_per_stage = Scalar(config_.reference_share * ts_s_);
  const Scalar v_economic = Scalar(v_economic_mps_);
  const Scalar q_speed = Scalar(config_.q_speed);
  // The speed bound is not taken below the speed at which a piece counts as flown. Near the stop
  // the envelope falls to zero as the square root of the distance left, so a millimetre's change
  // in a stage's prediction moves its bound by centimetres a second and the rows at rest flip
  // between the speed's bound and the abscissa's from one period to the next, each flip dozens
  // of solver passes. The stop itself is the abscissa's row,
  // and the target still follows the envelope down to rest.
  const Scalar creep_mps = Scalar(progress_detail::kDoneMps);
  // The speed the target may reach by each stage, speeding up at reference_share of the bound
  // from the present speed: without it the target is the economic speed at once and every stage
  // of a speed-up holds its acceleration row.
  Scalar v_ramp_mps = Scalar(speed_);
  for (int k = 1; k <= kHorizon; ++k) {
    double sigma_bar = sigma_ + speed_ * k * ts_s_;
    if (have_plan_) {
      const int src = 1 + k;
      sigma_bar = src <= kHorizon
                      ? plan_(0, src)
                      : plan_(0, kHorizon) + plan_(1, kHorizon) * (src - kHorizon) * ts_s_;
    }
    Scalar ds_bar = Scalar(sigma_bar - sigma_);
    if (ds_bar > ahead_m) ds_bar = ahead_m;
    if (ds_bar < Scalar(0)) ds_bar = Scalar(0);
    Scalar v_brake = 0, accel_limit = 0;
    walk.limits(ds_bar, v_brake, accel_limit);
    // Planned within the same share of the acceleration limit as the braking: the vehicle
    // follows its reference a little late and catches up, beyond what the reference asks.
    const Scalar a_limit = decel_share * accel_limit;
    v_ramp_mps += ramp_per_stage * a_limit;
    Scalar v_target = v_brake < v_economic ? v_brake : v_economic;
    if (v_ramp_mps < v_target) v_target = v_ramp_mps;
    const int col = k - 1;
    qp_.x_lower(0, col) = -inf;
    qp_.x_upper(0, col) = ahead_m;
    qp_.x_lower(1, col) = Scalar(0);
    qp_.x_upper(1, col) = v_brake > creep_mps ? v_brake : creep_mps;
    qp_.x_lower(2, col) = -a_limit;
    qp_.x_upper(2, col) = a_limit;
    qp_.q_linear(0, k) = Scalar(0);
    qp_.q_linear(1, k) = -q_speed * v_target;
    qp_.q_linear(2, k) = Scalar(0);
  }
}

template <typename Scalar>
void ProgressMpc<Scalar>::solveAndDecide() {
  if (warm_) solver_.shiftWarmStart();
  solver::SolverSettings<Scalar> settings;
  // A cold start at a piece's start needs about 100 passes (docs/path-frame-and-contouring.md
  // "Contouring"); beyond the cap the last decision, shifted, is flown.
  settings.max_iterations = kMaxIterations;
  const solver::SolveStatus s = solver_.solve(qp_, warm_, settings);
  if (s == solver::SolveStatus::kOptimal) {
    plan_ = solver_.solution().x.template cast<double>();
    plan_.row(0).array() += sigma_;
    shifts_ = 0;
    have_plan_ = true;
    warm_ = true;
    status_ = ProgressStatus::kSolved;
  } else if (have_plan_ && shifts_ + 1 < kHorizon) {
    // The last decision, one period older: its stages shift by one, so that its stage 0 is this
    // period's start (taken from its stage 1 above). The next solve starts cold.
    ++shifts_;
    for (int k = 0; k < kHorizon; ++k) plan_.col(k) = plan_.col(k + 1);
    warm_ = false;
    status_ = ProgressStatus::kShiftedPlan;
  } else {
    // Nothing to fall back on: the window rests where it is (the vehicle's MPC brings the
    // vehicle to rest on the path) and the next period tries again.
    restWindow();
    warm_ = false;
    status_ = ProgressStatus::kStopped;
  }
}

}  // namespace airtube::control
