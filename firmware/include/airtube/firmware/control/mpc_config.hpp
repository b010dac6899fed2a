#pragma once
/// @file
/// Configuration of the MPC path follower: the weight profile, the tube, the attitude limits and
/// the fallback policy. Plain data, checked by MpcController::setup.

#include <cstdint>

#include "airtube/firmware/control/control_period.hpp"
#include "airtube/firmware/route/progress_path.hpp"

namespace airtube::control {

/// Weights of the QP cost (per unit squared; positions in m, velocities in m/s, angles in rad,
/// rates in rad/s, forces in N). Q weighs stages 1..N-1, P = Q the terminal stage.
struct MpcWeights {
  double q_position = 1.0;
  double q_velocity = 1.0;
  double q_attitude = 0.0;     ///< roll, pitch, yaw
  double q_rate = 0.0;         ///< body rates
  double r_force = 1e-4;       ///< each motor force ...
  bool r_on_deviation = true;  ///< ... on its deviation from hover (else the absolute force)
  /// Seed code: every stage also pulled toward the horizon's last reference point.
  double pull_to_last = 0.0;
  /// Seed code: the terminal position equals the last reference point (kept as an exact L1
  /// penalty with terminal_weight_per_m, so it is the hard equality whenever that is feasible).
  bool terminal_position_equality = false;
  /// Exact L1 penalty on leaving the tube, per m and stage. It reproduces the hard tube whenever
  /// that is feasible only if it exceeds the hard tube's multipliers, which scale with the force
  /// weight: the seed's R = 10 on hover forces of 1962 N needs about 2.5e6 (see docs/flying.md).
  double tube_weight_per_m = 1e4;
  double terminal_weight_per_m = 1e5;  ///< seed terminal equality (L1)
};

/// The seed paper's weights: P = Q = W = I3 on position and velocity error, R = 10 I4 on the
/// absolute motor forces, plus the convex parts of the authors' code (the pull toward the last
/// reference point and the terminal position equality). The code's negative velocity weight is
/// non-convex and left out.
inline MpcWeights seedWeights() {
  MpcWeights w;
  w.q_position = 1.0;
  w.q_velocity = 1.0;
  w.r_force = 10.0;
  w.r_on_deviation = false;
  w.pull_to_last = 1.0;
  w.terminal_position_equality = true;
  w.tube_weight_per_m = 1e7;
  w.terminal_weight_per_m = 1e7;
  return w;
}

/// Our weights for a smooth, comfortable, feasible flight: unit position and velocity error, a
/// light weight on each motor force's deviation from hover, and small attitude and rate weights
/// that keep the unmodelled couplings of the nonlinear plant (yaw) damped.
inline MpcWeights defaultWeights() {
  MpcWeights w;
  w.q_position = 1.0;
  w.q_velocity = 1.0;
  w.q_attitude = 1.0;
  w.q_rate = 1.0;
  w.r_force = 1e-4;
  w.r_on_deviation = true;
  return w;
}

/// The frame the tube's box is drawn in around each stage's reference point.
enum class TubeFrame : std::uint8_t {
  /// East, north, up: the seed paper's box. Being behind schedule is leaving the tube.
  kWorld = 0,
  /// The path's own frame at the reference point (route/path_frame.hpp): the box bounds the
  /// displacement along the normal and the binormal, and the displacement along the tangent is
  /// free (progress is the cost's business, not the tube's). Where the route holds (no tangent)
  /// the box is the world one. A square in the normal plane, not a disk: a disk is not a set
  /// of linear rows, and the square's half-width is the radius a vehicle must keep to anyway.
  kPath = 1,
};

/// The settings of the progress decision.
struct ProgressConfig {
  route::ProgressLimits limits;
  double time_energy_weight = 1.0;  ///< 0: minimum energy ... 1: minimum time
  double max_lead_m = 20;           ///< the window's start at most this far ahead of the vehicle
  /// Share of the acceleration limits the progress QP's acceleration bound holds. The vehicle
  /// follows its reference a little late and catches up beyond what the reference asks, so the
  /// reference is planned below the limits: at reference_share of this bound. The flown peaks
  /// against the limits are in docs/path-frame-and-contouring.md ("The comfort limits").
  double decel_share = 0.95;
  /// Share of that bound (decel_share of the limit) the decision's own shape plans with: the
  /// braking envelope (route/progress_path.hpp) and the speed target's ramp from the present
  /// speed (progress_mpc.hpp). What is left is the QP's room for the jerk-limited turns into and
  /// out of a braking or a speed-up, so that in nominal flight no acceleration row is held and
  /// the solver's passes stay few (docs/path-frame-and-contouring.md "The progress QP's working
  /// set"). At 1 the envelope brakes at the bound itself and every stage of a braking holds it.
  double reference_share = 0.9;
  /// The vehicle's MPC weighs its velocity error this many times more than the tracking
  /// controller does: the reference's position along the path is the progress decision's, so it
  /// is the speed that matters. At 1 the catch-up after each speed change reached 2.32 m/s^2.
  double velocity_weight_scale = 4.0;
  double rotor_disk_area_m2 = 12.566;  ///< of one rotor (the report's energy model)
  double air_density_kgpm3 = 1.225;
  double drag_area_m2 = 1.5;  ///< Cd A of the vehicle (the plant's default)
  double q_speed = 1.0;       ///< q_v: per (m/s)^2
  double q_accel = 1.0;       ///< q_a: per (m/s^2)^2
  double r_jerk = 1.0;        ///< r_j: per (m/s^3)^2
};

/// What decides the reference of the vehicle's MPC.
enum class ControllerKind : std::uint8_t {
  /// The plan's timed reference (the seed paper's path follower): the point the plan reaches at
  /// each stage's time.
  kTracking = 0,
  /// Progress as a decision (progress_mpc.hpp): a small MPC decides how far along the path each
  /// stage is, under the speed and comfort limits and the time-energy weight; the tube is the
  /// path-frame one. The plan's holds are skipped, its timing is not used.
  kContouring = 1,
};

struct MpcConfig {
  ControllerKind controller = ControllerKind::kTracking;
  ProgressConfig progress;  ///< contouring only
  MpcWeights weights = defaultWeights();
  double ts_s = kControlPeriodS;  ///< control period
  double tube_radius_m = 50.0;    ///< the box half-width is tube_radius - vehicle width / 2
  TubeFrame tube_frame = TubeFrame::kWorld;
  double attitude_limit_deg = 30.0;  ///< |roll|, |pitch| bound; <= 0: none
  double attitude_weight_per_rad = 1e5;
  /// Solver passes per step. The largest count a flight's QPs needed in the wind campaigns
  /// (docs/flight-core.md "The solver on the failure path") was 327 passes (15 m/s, gusts, at a
  /// corner); the cap leaves 1.5 times that. A pass is about 2.2 us on the host; a 500-pass step is
  /// estimated at about 72 ms on a 480 MHz Cortex-M7, still inside the 100 ms period.
  int max_iterations = 500;
  /// Offset-free tracking: a constant acceleration disturbance (wind, the lift lost when
  /// tilted, model error) is estimated from the one-step prediction error of the velocity,
  /// d <- d + gain (error / Ts - d), and added to every stage's affine term. 0 turns it off.
  double disturbance_gain = 0.1;
  double disturbance_max_mps2 = 3.0;  ///< the estimate is clamped to this per axis
  /// Consecutive failed solves after which the controller holds position (1 s at 10 Hz; the
  /// shifted plan has 34 inputs left, so every fallback up to the hold has a planned input).
  int max_consecutive_fallbacks = 10;
};

}  // namespace airtube::control
