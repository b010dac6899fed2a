#include "airtube/sim/nonlinear_plant.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "airtube/firmware/model/mixer.hpp"

namespace airtube::sim {
namespace {

const char* const kStateNames[model::kNumStates] = {"x_m",     "y_m",     "z_m",      "vx_mps",
                                                    "vy_mps",  "vz_mps",  "roll_rad", "pitch_rad",
                                                    "yaw_rad", "p_radps", "q_radps",  "r_radps"};

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("plant: " + what);
}

}  // namespace

NonlinearPlant::NonlinearPlant(const Params& params, const PlantConfig& config)
    : params_(params), config_(config) {
  if (!params_.isValid()) fail("vehicle parameters are not valid (non-finite or non-positive)");
  if (!std::isfinite(config_.substep_s) || config_.substep_s <= 0.0 || config_.substep_s > 0.1) {
    std::ostringstream msg;
    msg << "substep_s must be in (0, 0.1] s, got " << config_.substep_s;
    fail(msg.str());
  }
}

void NonlinearPlant::reset(const State& state, double time_s) {
  for (int i = 0; i < model::kNumStates; ++i) {
    if (!std::isfinite(state(i))) {
      std::ostringstream msg;
      msg << "state component " << kStateNames[i] << " is not finite (" << state(i) << ")";
      fail(msg.str());
    }
  }
  if (!std::isfinite(time_s)) fail("reset time is not finite");
  state_ = state;
  time_s_ = time_s;
  contacts_.clear();
  on_ground_ = config_.ground_contact && state_(model::kPosZ) <= 0.0;
  if (on_ground_) state_(model::kPosZ) = 0.0;
}

State NonlinearPlant::rk4Step(const Params& params, const State& state, const Forces& forces_n,
                              double dt_s) {
  const State k1 = nonlinearDerivative(params, state, forces_n);
  const State k2 = nonlinearDerivative(params, state + 0.5 * dt_s * k1, forces_n);
  const State k3 = nonlinearDerivative(params, state + 0.5 * dt_s * k2, forces_n);
  const State k4 = nonlinearDerivative(params, state + dt_s * k3, forces_n);
  return state + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

State NonlinearPlant::rk4StepWithDrag(const State& state, const Forces& forces_n,
                                      double dt_s) const {
  auto derivative = [&](const State& x) {
    State dx = nonlinearDerivative(params_, x, forces_n);
    dx.segment<3>(model::kVelX) += airspeedDragAccel(x.segment<3>(model::kVelX), params_.mass_kg);
    return dx;
  };
  const State k1 = derivative(state);
  const State k2 = derivative(state + 0.5 * dt_s * k1);
  const State k3 = derivative(state + 0.5 * dt_s * k2);
  const State k4 = derivative(state + dt_s * k3);
  return state + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

void NonlinearPlant::advance(const Forces& forces_n, double duration_s) {
  for (int i = 0; i < model::kNumInputs; ++i) {
    const double f = forces_n(i);
    if (!std::isfinite(f) || f < params_.motor_force_min_n - 1.0 ||
        f > params_.motor_force_max_n + 1.0) {
      std::ostringstream msg;
      msg << "motor " << (i + 1) << " force " << f << " N is outside [" << params_.motor_force_min_n
          << ", " << params_.motor_force_max_n << "] N";
      fail(msg.str());
    }
  }
  if (!std::isfinite(duration_s) || duration_s <= 0.0) {
    std::ostringstream msg;
    msg << "duration_s must be positive and finite, got " << duration_s;
    fail(msg.str());
  }
  // Whole sub-steps of equal length (the period is not always a multiple of the sub-step).
  const int steps = static_cast<int>(std::ceil(duration_s / config_.substep_s - 1e-9));
  const double dt_s = duration_s / steps;
  // A constant external acceleration (the external force, and with airspeed drag off the
  // wind's push) enters only dv = ... + a (nothing depends on position or velocity), so adding
  // its exact effect after each RK4 step is exact superposition. The airspeed drag depends on
  // the velocity: it is part of every RK4 stage.
  const Eigen::Vector3d a_ext = (external_force_n_ + windPushN()) / params_.mass_kg;
  for (int i = 0; i < steps; ++i) {
    const bool airborne_before = state_(model::kPosZ) > 0.0;
    if (aero_.airspeed_drag && !on_ground_) {
      accumulateDragWork(state_.segment<3>(model::kVelX), dt_s);
      state_ = rk4StepWithDrag(state_, forces_n, dt_s);
    } else {
      state_ = rk4Step(params_, state_, forces_n, dt_s);
    }
    state_.head<3>() += 0.5 * a_ext * dt_s * dt_s;
    state_.segment<3>(3) += a_ext * dt_s;
    if (config_.ground_contact)
      applyGroundContact(forces_n, airborne_before, time_s_ + (i + 1) * dt_s);
  }
  time_s_ += duration_s;
  for (int i = 0; i < model::kNumStates; ++i) {
    if (!std::isfinite(state_(i))) {
      std::ostringstream msg;
      msg << "integration diverged: " << kStateNames[i] << " became " << state_(i);
      fail(msg.str());
    }
  }
}

void NonlinearPlant::applyGroundContact(const Forces& forces_n, bool airborne_before,
                                        double contact_t_s) {
  using model::kPosZ;
  using model::kVelZ;
  if (state_(kPosZ) > 0.0) {
    on_ground_ = false;
    return;
  }
  if (airborne_before) recordContact(state_, contact_t_s);  // its speed and attitude of the air
  state_(kPosZ) = 0.0;
  if (state_(kVelZ) < 0.0) state_(kVelZ) = 0.0;
  // Vertical thrust component against the weight: resting unless the rotors lift it.
  const double thrust_n = forces_n.sum();
  const double vertical_n =
      thrust_n * std::cos(state_(model::kRoll)) * std::cos(state_(model::kPitch));
  if (vertical_n <= params_.mass_kg * params_.gravity_mps2) {
    on_ground_ = true;
    state_.segment<3>(model::kVelX).setZero();
    state_(model::kRoll) = 0.0;
    state_(model::kPitch) = 0.0;
    state_.segment<3>(model::kRateP).setZero();
  } else {
    on_ground_ = false;
  }
}

}  // namespace airtube::sim
