#pragma once
/// @file
/// What a flight needs of a plant: set a state, hold four motor forces for a while, read the
/// state. Implemented by the nonlinear plant (the desktop simulator) and by the linear plant
/// (the seed paper's own model, used to reproduce its results).

#include "airtube/sim/nonlinear_dynamics.hpp"

namespace airtube::sim {

class Plant {
 public:
  virtual ~Plant() = default;
  /// Sets the state. Throws std::invalid_argument naming a non-finite component.
  virtual void reset(const State& state, double time_s = 0.0) = 0;
  /// Holds forces_n (N) for duration_s. Throws std::invalid_argument for bad forces or duration.
  virtual void advance(const Forces& forces_n, double duration_s) = 0;
  virtual const State& state() const = 0;
  virtual double timeS() const = 0;
  /// Short name for reports: "linear" or "nonlinear".
  virtual const char* name() const = 0;
};

}  // namespace airtube::sim
