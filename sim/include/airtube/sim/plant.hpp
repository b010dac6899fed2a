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
  /// An external force (N, world frame: wind) held from now on, until set again.
  void setExternalForce(const Eigen::Vector3d& force_n) { external_force_n_ = force_n; }
  const Eigen::Vector3d& externalForce() const { return external_force_n_; }

 protected:
  Eigen::Vector3d external_force_n_ = Eigen::Vector3d::Zero();
};

}  // namespace airtube::sim
