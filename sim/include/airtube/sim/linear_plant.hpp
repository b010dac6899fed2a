#pragma once
/// @file
/// The seed paper's plant: its linear hover model discretised with forward Euler at the control
/// period, z(k+1) = A z(k) + B u(k) + c, with the ground the flight computer now lands on (at
/// z = 0, as in the nonlinear plant: ground idle at the stops would otherwise be a fall; the
/// paper's plant had none).

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/sim/plant.hpp"

namespace airtube::sim {

class LinearPlant final : public Plant {
 public:
  /// Throws std::invalid_argument for invalid parameters or a non-positive period.
  LinearPlant(const Params& params, double period_s);

  void reset(const State& state, double time_s = 0.0) override;
  /// duration_s must be the period given at construction (within 1e-9 s): the model is discrete.
  void advance(const Forces& forces_n, double duration_s) override;
  const State& state() const override { return state_; }
  double timeS() const override { return time_s_; }
  const char* name() const override { return "linear"; }

 private:
  Params params_;
  model::DiscreteLinearModel<double> model_;
  State state_ = State::Zero();
  double time_s_ = 0;
};

}  // namespace airtube::sim
