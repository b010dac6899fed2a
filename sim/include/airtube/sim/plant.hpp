#pragma once
/// @file
/// What a flight needs of a plant: set a state, hold four motor forces for a while, read the
/// state. Implemented by the nonlinear plant (the desktop simulator) and by the linear plant
/// (the seed paper's own model, used to reproduce its results).

#include <vector>

#include "airtube/sim/aero.hpp"
#include "airtube/sim/ground_contact.hpp"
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
  /// An external force (N, world frame) held from now on, until set again (besides the drag).
  void setExternalForce(const Eigen::Vector3d& force_n) { external_force_n_ = force_n; }
  const Eigen::Vector3d& externalForce() const { return external_force_n_; }
  /// The aerodynamic model (aero.hpp). Throws std::invalid_argument for bad values.
  void setAero(const AeroConfig& aero) {
    aero.validate();
    aero_ = aero;
  }
  const AeroConfig& aero() const { return aero_; }
  /// The wind (m/s, world frame) from now on, until set again. Throws std::invalid_argument
  /// when it is not finite.
  void setWind(const Eigen::Vector3d& wind_mps);
  const Eigen::Vector3d& wind() const { return wind_mps_; }
  /// Work done against the airspeed drag since the start (J): what the rotors paid for it.
  double dragEnergyJ() const { return drag_energy_j_; }
  /// Every contact with the ground from the air since the last reset, in order.
  const std::vector<GroundContact>& groundContacts() const { return contacts_; }

 protected:
  /// The drag's acceleration (m/s^2) at a velocity; zero with airspeed drag off.
  Eigen::Vector3d airspeedDragAccel(const Eigen::Vector3d& velocity_mps, double mass_kg) const {
    if (!aero_.airspeed_drag) return Eigen::Vector3d::Zero();
    return dragForceN(aero_, velocity_mps, wind_mps_) / mass_kg;
  }
  /// The seed paper's push of the wind (N) with airspeed drag off; zero with it on.
  Eigen::Vector3d windPushN() const {
    if (aero_.airspeed_drag) return Eigen::Vector3d::Zero();
    return dragForceN(aero_, Eigen::Vector3d::Zero(), wind_mps_);
  }
  /// Adds the drag's work over dt_s at a velocity (airspeed drag only).
  void accumulateDragWork(const Eigen::Vector3d& velocity_mps, double dt_s) {
    if (aero_.airspeed_drag) drag_energy_j_ += dragPowerW(aero_, velocity_mps, wind_mps_) * dt_s;
  }

  /// The state x has just met the ground at t_s (called by the plants' ground models).
  void recordContact(const State& x, double t_s) { contacts_.push_back(contactOf(x, t_s)); }

  std::vector<GroundContact> contacts_;
  Eigen::Vector3d external_force_n_ = Eigen::Vector3d::Zero();
  AeroConfig aero_;
  Eigen::Vector3d wind_mps_ = Eigen::Vector3d::Zero();
  double drag_energy_j_ = 0;
};

}  // namespace airtube::sim
