#include "airtube/sim/linear_plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::sim {

LinearPlant::LinearPlant(const Params& params, double period_s) : params_(params) {
  if (!params.isValid()) throw std::invalid_argument("LinearPlant: invalid vehicle parameters");
  if (!std::isfinite(period_s) || period_s <= 0) {
    throw std::invalid_argument("LinearPlant: period_s must be positive, got " +
                                std::to_string(period_s));
  }
  model_ = model::discretize(model::continuousLinearModel(params), period_s,
                             model::Discretization::kForwardEuler);
}

void LinearPlant::reset(const State& state, double time_s) {
  for (int i = 0; i < state.size(); ++i) {
    if (!std::isfinite(state(i))) {
      throw std::invalid_argument("LinearPlant::reset: state component " + std::to_string(i) +
                                  " is not finite");
    }
  }
  state_ = state;
  time_s_ = time_s;
  contacts_.clear();
}

void LinearPlant::advance(const Forces& forces_n, double duration_s) {
  if (std::fabs(duration_s - model_.dt_s) > 1e-9) {
    throw std::invalid_argument("LinearPlant::advance: duration " + std::to_string(duration_s) +
                                " s differs from the model's period " +
                                std::to_string(model_.dt_s) + " s");
  }
  for (int i = 0; i < 4; ++i) {
    const double f = forces_n(i);
    if (!std::isfinite(f) || f < params_.motor_force_min_n - 1.0 ||
        f > params_.motor_force_max_n + 1.0) {
      throw std::invalid_argument("LinearPlant::advance: motor " + std::to_string(i + 1) +
                                  " force " + std::to_string(f) + " N is outside [" +
                                  std::to_string(params_.motor_force_min_n) + ", " +
                                  std::to_string(params_.motor_force_max_n) + "]");
    }
  }
  // The external force, the wind's push (airspeed drag off) or the drag at the period's start
  // velocity: forward Euler, as the rest of the linear model.
  const Eigen::Vector3d velocity_mps = state_.segment<3>(model::kVelX);
  const bool airborne = state_(model::kPosZ) > 0.0;
  if (airborne) accumulateDragWork(velocity_mps, duration_s);
  const Eigen::Vector3d drag_mps2 =
      airborne ? airspeedDragAccel(velocity_mps, params_.mass_kg) : Eigen::Vector3d::Zero();
  state_ = model_.a * state_ + model_.b * forces_n + model_.c;
  state_.segment<3>(3) +=
      ((external_force_n_ + windPushN()) / params_.mass_kg + drag_mps2) * duration_s;
  // Ground contact, as in the nonlinear plant: the vehicle cannot sink below z = 0, and on the
  // ground with the thrust not above its weight it rests (yaw kept).
  if (state_(model::kPosZ) <= 0.0) {
    if (airborne) recordContact(state_, time_s_ + duration_s);
    state_(model::kPosZ) = 0.0;
    if (state_(model::kVelZ) < 0) state_(model::kVelZ) = 0.0;
    if (forces_n.sum() <= params_.mass_kg * params_.gravity_mps2) {
      state_.segment<3>(model::kVelX).setZero();
      state_(model::kRoll) = 0.0;
      state_(model::kPitch) = 0.0;
      state_.segment<3>(model::kRateP).setZero();
    }
  }
  time_s_ += duration_s;
}

}  // namespace airtube::sim
