#pragma once
/// @file
/// One flight in one process: the firmware controller and a plant, stepped every control
/// period, everything recorded. No LCM: for tests and quick studies (airtube-fly).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/hil/esc_model.hpp"
#include "airtube/sim/motor_spread.hpp"
#include "airtube/sim/navigation.hpp"
#include "airtube/sim/plant.hpp"
#include "airtube/sim/wind.hpp"

namespace airtube::fly {

struct FlightOptions {
  double period_s = app::kControlPeriodS;
  double landing_tolerance_m = 2.0;  ///< landed: within this of the stop, slower than 0.5 m/s
  double landed_speed_mps = route::kLandedSpeedMps;
  double extra_time_s = 120.0;  ///< the flight is given up this long after the plan's end
  /// Drive the plant through the DShot chain (EscCommander -> frames -> the bridge's ESC model)
  /// instead of applying the commanded forces directly: what the LCM flight does, in one process.
  bool esc_chain = false;
  hil::EscConfig esc;
  sim::WindConfig wind;  ///< off unless a mean or gusts are set
  /// The plant's drag; set on the plant by runFlight (airspeed drag on unless --drag off).
  sim::AeroConfig aero;
  /// After the flight computer has disarmed, the plant keeps running this long (motors as
  /// commanded, i.e. stopped) to show that the vehicle stays where it landed.
  double after_landing_s = 20.0;
  /// Fault injection for studies and tests: from this mission time on, no state reaches the
  /// flight computer for stale_gap_s (its own clock still runs: the failsafe).
  double stale_from_s = -1, stale_gap_s = 0;
  /// The navigation unit the flight computer reads (sim/navigation.hpp; truth by default) and
  /// the seed of its errors. The core's CoreConfig::nav.latency_s should be its latency.
  sim::NavGrade nav_grade = sim::NavGrade::kTruth;
  std::uint64_t nav_seed = 7;
  /// Fault injection: from this mission time on, for nav_jump_s, the solution is nav_jump_m
  /// east of where the unit put it (a multipath jump).
  double nav_jump_from_s = -1, nav_jump_s = 0, nav_jump_m = 0;
  /// The motors as built: per-motor thrust scale and lag between the forces and the plant.
  sim::MotorSpreadConfig motors;
  /// Fault injection: motor `stopped_motor` (1..4; 0: none) gives no thrust from stop_at_s on.
  int stopped_motor = 0;
  double stop_at_s = 0;
  /// Fault injection: each state is lost on its way to the flight computer with this chance
  /// (seeded by fault_seed); the period passes on the core's own clock, as in a gap.
  double drop_rate = 0;
  std::uint64_t fault_seed = 1;
};

/// One control period: the state measured at t_s, the reference at t_s, the command applied
/// from t_s to t_s + period, and what the controller reported.
struct StepRecord {
  double t_s = 0;
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();  ///< the true state
  /// What the flight computer was given: the navigation solution (latency_s old), with faults.
  Eigen::Matrix<double, 12, 1> nav_x = Eigen::Matrix<double, 12, 1>::Zero();
  /// The unit's own error: its solution minus the truth at the solution's time of validity.
  Eigen::Matrix<double, 12, 1> nav_error = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Vector3d ref_position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector4d u_n = Eigen::Vector4d::Zero();  ///< forces applied over the period (N)
  double solve_us = 0;
  int iterations = 0;
  int status = 0;  ///< solver::SolveStatus
  bool fallback = false;
  bool holding = false;
  int leg = 0;
  int active_state_bounds = 0;
  double predicted_soft_violation = 0;
  int rung = 0;   ///< app::Rung of the command
  int phase = 0;  ///< app::Phase
  /// Work done against the airspeed drag from the start up to t_s (J; the plant's own sum over
  /// its sub-steps, on the true airspeed).
  double drag_energy_j = 0;
};

struct FlightLog {
  std::vector<StepRecord> steps;
  bool completed = false;  ///< the flight computer disarmed after landing at the final stop
  bool disarmed = false;   ///< the flight computer disarmed (completed or not)
  double wall_time_s = 0;
  /// After the disarm (FlightOptions::after_landing_s): the largest horizontal distance from
  /// where it was disarmed and the largest height (m). A vehicle that stays on the ground: 0.
  std::string nav_grade = "truth";
  double nav_latency_s = 0;
  /// The flight computer's navigation filter: solutions replaced by its prediction, re-syncs.
  std::int64_t nav_rejected = 0, nav_resyncs = 0;
  /// The vehicle's contacts with the ground. Exact (from the plant, at its sub-step) for an
  /// in-process flight; for a log read back they are found in the recorded states.
  std::vector<sim::GroundContact> contacts;
  bool contacts_from_plant = false;
  bool has_after_landing = false;
  double after_landing_max_distance_m = 0;
  double after_landing_max_height_m = 0;
};

/// Progress: called about every 1 % of the plan's duration with the step just taken.
using ProgressFn = std::function<void(const StepRecord&, double plan_duration_s)>;

/// Flies the route loaded into `core` from rest on the ground at its first stop, one state a
/// period into the flight computer's core and its command onto the plant, until the core has
/// disarmed, or until extra_time_s after the plan's end.
/// Scalar: double or float, the precision of the core's controller (the float firmware images).
template <typename Scalar>
FlightLog runFlight(app::FlightCore<Scalar>& core, const FlightOptions& options, sim::Plant& plant,
                    const ProgressFn& progress = {});

}  // namespace airtube::fly
