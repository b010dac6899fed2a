#pragma once
/// @file
/// The desktop plant: nonlinear dynamics integrated with RK4 at a fixed sub-step, with ground
/// contact, and a checked boundary (NaN/Inf or out-of-range values are rejected with a clear
/// std::invalid_argument).

#include "airtube/sim/nonlinear_dynamics.hpp"
#include "airtube/sim/plant.hpp"

namespace airtube::sim {

/// Settings of the integrator.
struct PlantConfig {
  /// RK4 step; a control period is split into whole sub-steps. 2 ms flies the bay route as
  /// accurately as 1 ms against a 0.5 ms reference (1.7 um airborne), at half the cost.
  double substep_s = 2e-3;
  bool ground_contact = true;
};

/// Nonlinear plant with ground contact.
///
/// Ground model: the ground is the plane z = 0. When a sub-step ends below it the vehicle is
/// put back on it and its downward velocity removed. While on the ground with the vertical
/// thrust component not exceeding the weight, the vehicle rests: velocity, body rates, roll and
/// pitch are zero (it sits level on its skids; yaw is kept). Thrust above the weight lifts it off.
class NonlinearPlant final : public Plant {
 public:
  /// Throws std::invalid_argument if the parameters or the config are invalid.
  NonlinearPlant(const Params& params, const PlantConfig& config);

  /// Sets the state. Throws std::invalid_argument naming the first non-finite component.
  void reset(const State& state, double time_s = 0.0) override;

  /// Integrates over duration_s (a positive multiple of nothing in particular: the last sub-step
  /// is shortened to land exactly on the end) with the forces held constant. Throws
  /// std::invalid_argument for non-finite or negative forces, forces above the motor maximum by
  /// more than 1 N, or a non-positive / non-finite duration.
  void advance(const Forces& forces_n, double duration_s) override;

  const State& state() const override { return state_; }
  double timeS() const override { return time_s_; }
  const char* name() const override { return "nonlinear"; }
  [[nodiscard]] bool onGround() const { return on_ground_; }
  const Params& params() const { return params_; }

  /// One RK4 step of the free-flight dynamics (no ground contact), exposed for the tests.
  static State rk4Step(const Params& params, const State& state, const Forces& forces_n,
                       double dt_s);

 private:
  /// `airborne_before`: the vehicle was above the ground before the sub-step ending at
  /// contact_t_s (a contact is recorded when it meets it).
  void applyGroundContact(const Forces& forces_n, bool airborne_before, double contact_t_s);
  /// rk4Step with the airspeed drag in every stage (the wind held over the step).
  State rk4StepWithDrag(const State& state, const Forces& forces_n, double dt_s) const;

  Params params_;
  PlantConfig config_;
  State state_ = State::Zero();
  double time_s_ = 0.0;
  bool on_ground_ = false;
};

}  // namespace airtube::sim
