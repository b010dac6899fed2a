#pragma once
/// @file
/// Progress as a decision (the seed paper's future work, section 7): a small MPC over the
/// abscissa sigma along the current leg of the path (one piece, ground to ground), its rate and its
/// acceleration, with the jerk as its input. Every control period it decides how far along the path
/// each of the N + 1 stages of the vehicle's MPC should be, under the speed limit and the comfort
/// limits, and hands the vehicle's MPC that window (positions and velocities on the path). The
/// vehicle's MPC then keeps the vehicle in the path-frame tube around it. See
/// docs/path-frame-and-contouring.md "Contouring".
///
///   state (sigma m, v m/s, a m/s^2), input j (m/s^3), exact zero-order-hold triple integrator
///   min  sum_k  1/2 q_v (v_k - v_target_k)^2 + 1/2 q_a a_k^2 + 1/2 r_j j_k^2
///   s.t. |j_k| <= j_max                                       (hard)
///        sigma_k <= length                                    (exact L1 penalty)
///        0 <= v_k <= max(v_brake(sigma_bar_k), v_creep)       (exact L1 penalty)
///        |a_k| <= a_max(sigma_bar_k)                          (exact L1 penalty)
///
/// sigma_bar_k is the last solution's prediction of stage k (shifted one period): the limits are
/// those of where the stage will be. v_creep is the speed below which a piece counts as flown: the
/// stop is the abscissa's row, so the speed's need not follow the envelope's square root to zero
/// (where a stage's prediction moving by a millimetre moves its bound by centimetres a second).
/// v_brake (route/progress_path.hpp) is the speed from which the rest of the piece can still be
/// flown within its limits and brought to rest at its end: the horizon is shorter than a braking
/// from cruise, so the stop must be foreseen by the bound, not by the horizon.
///
/// The trade between trip time and energy is one weight w in [0, 1] (time_energy_weight): the trip
/// costs E + lambda T, energy plus lambda times the time, with lambda = w / (1 - w) P_hover. Per
/// metre of cruise that is (P(v) + lambda) / v, P(v) the rotor power at steady speed v (momentum
/// theory for the induced part, the drag's power: the flight report's energy model). v_target is
/// the speed that minimises it, capped by the limits: w = 0 is the minimum-energy speed (about
/// 32 m/s for the 800 kg vehicle with 1.5 m^2 of drag area), w = 1 is the minimum time (the speed
/// limit), w = 0.5 values a second of trip at the energy of a second of hover. The target of stage
/// k is also capped by a ramp from the present speed at reference_share of the acceleration
/// bound, and the envelope brakes at that share too: the bounds are the QP's room to turn into a
/// speed change within the jerk limit, not the shape of the decision, so they are seldom held.
///
/// The vehicle's own progress bounds the decision: the window's start is kept at most max_lead_m
/// ahead of the vehicle's projection on the path, so that a vehicle held back (a headwind stronger
/// than planned) is waited for instead of chased.
///
/// No heap: the QP and its solver (the airtube dual active-set method at 3 states, 1 input,
/// N = 35) live in the object.

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/control/mpc_config.hpp"
#include "airtube/firmware/route/path_walker.hpp"
#include "airtube/firmware/route/progress_path.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"

namespace airtube::control {

/// The progress QP's sizes: state (sigma, v, a), input (the jerk), three soft rows a stage.
inline constexpr int kProgressStates = 3;
inline constexpr int kProgressInputs = 1;
inline constexpr int kProgressRows = 3;
inline constexpr int kProgressMaxActive = 40;  ///< working-set capacity of the progress QP

/// True when every setting is finite and in range (weights >= 0, the limits > 0, w in [0, 1]).
[[nodiscard]] bool progressConfigValid(const ProgressConfig& c);

/// The speed (m/s) in (0, v_cap] that minimises (P(v) + lambda) / v for the vehicle of `mass_kg`
/// (see the file comment); v_cap when w = 1. A bounded scan in 0.05 m/s steps.
double economicSpeedMps(const ProgressConfig& c, double mass_kg, double gravity_mps2,
                        double v_cap_mps);

/// Why the last progress step ended as it did.
enum class ProgressStatus : std::uint8_t {
  kSolved = 0,   ///< the QP was solved
  kWaiting,      ///< at rest at the end of a piece (a stop's dwell, the flight's start)
  kShiftedPlan,  ///< the QP failed: the previous decision, shifted one period
  kStopped,      ///< the QP failed with no previous decision: the window rests where it is
  kNoPath,       ///< no path prepared
  kFinished,     ///< at rest at the end of the route
};

template <typename Scalar>
class ProgressMpc {
 public:
  static constexpr int kHorizon = solver::kFlightHorizon;
  static constexpr int kMaxActive = kProgressMaxActive;
  static constexpr int kMaxIterations = 300;  ///< solver passes a period at most
  using Qp = solver::OcpQp<Scalar, kProgressStates, kProgressInputs, kHorizon, kProgressRows>;
  using Solver = solver::DualActiveSetSolver<Scalar, kProgressStates, kProgressInputs, kHorizon,
                                             kProgressRows, kMaxActive>;

  /// Checks the settings and factors the QP (period ts_s). False on bad settings.
  [[nodiscard]] bool setup(const ProgressConfig& config, double ts_s, double mass_kg,
                           double gravity_mps2);
  /// Builds the path of `plan` (which must outlive this object's use of it), with the comfort
  /// limits capped by the plan's own (its cruise speed, its accelerations along level and
  /// vertical track). False when it does not build (ProgressPath::build).
  [[nodiscard]] bool preparePath(const route::RoutePlan& plan);
  /// Back to the start of the route, waiting there until depart_at_s.
  void restart(double depart_at_s);
  /// Lets the window leave stop `stop` (where it waits at rest) at depart_at_s.
  void scheduleDeparture(int stop, double depart_at_s);

  /// One period at mission time t_s for the vehicle at position p_m with velocity v_mps (world).
  /// Fills the window: stage k's reference position and velocity.
  [[nodiscard]] ProgressStatus step(const Eigen::Vector3d& p_m, const Eigen::Vector3d& v_mps,
                                    double t_s, Eigen::Matrix<double, 3, kHorizon + 1>& position_m,
                                    Eigen::Matrix<double, 3, kHorizon + 1>& velocity_mps);

  /// True while the window rests at (or within arrive_m of) the end of the piece that lands at
  /// `stop`, and no departure from it is scheduled: the vehicle may land there now.
  [[nodiscard]] bool arrivingAt(int stop, double arrive_m) const;
  int leg() const { return path_.numPieces() > 0 ? path_.piece(piece_).leg : 0; }
  int piece() const { return piece_; }
  /// Abscissa of the window's start within the current piece (m), its speed and acceleration.
  double sigmaM() const { return sigma_; }
  double speedMps() const { return speed_; }
  double accelMps2() const { return accel_; }
  double economicSpeed() const { return v_economic_mps_; }
  const route::ProgressPath& path() const { return path_; }
  const Solver& solver() const { return solver_; }
  const Qp& qp() const { return qp_; }
  [[nodiscard]] ProgressStatus lastStatus() const { return status_; }

 private:
  /// step: the window's start moves to the last decision's next stage (or on to the next piece).
  void advanceWindowStart();
  /// The decision: at rest where the window starts.
  void restWindow();
  using Walker = route::PathWalker<Scalar>;
  /// step: a window too far ahead of the vehicle's own progress waits for it (true: it moved).
  [[nodiscard]] bool waitForVehicle(Walker& walk, const Eigen::Vector3d& p_m,
                                    const Eigen::Vector3d& v_mps);
  /// step: each stage's bounds and speed target, where the stage will be.
  void setStageLimits(const route::PathPiece& piece, Walker& walk);
  /// step: the solve, and the decision it gives (or the fallback's).
  void solveAndDecide();
  /// The window's points and velocities at the decision's stages.
  void fillWindow(Walker& walk, Eigen::Matrix<double, 3, kHorizon + 1>& position_m,
                  Eigen::Matrix<double, 3, kHorizon + 1>& velocity_mps) const;
  void nextPiece();

  Qp qp_;
  Solver solver_;
  route::ProgressPath path_;
  ProgressConfig config_;
  double ts_s_ = kControlPeriodS;
  double mass_kg_ = 800, gravity_mps2_ = 9.81;
  double v_economic_mps_ = 0;
  int piece_ = 0;
  double sigma_ = 0, speed_ = 0, accel_ = 0;  ///< the window's start
  /// The decision of the last step, stage k (sigma, v, a), k = 0..N; valid when have_plan_.
  Eigen::Matrix<double, 3, kHorizon + 1> plan_ = Eigen::Matrix<double, 3, kHorizon + 1>::Zero();
  bool have_plan_ = false;
  int shifts_ = 0;  ///< failed solves since plan_ was decided (it is shifted once each)
  int departure_stop_ = 0;
  double departure_s_ = 0;
  bool ready_ = false;
  bool warm_ = false;
  ProgressStatus status_ = ProgressStatus::kNoPath;
};

extern template class ProgressMpc<double>;
extern template class ProgressMpc<float>;

}  // namespace airtube::control

// Compiled once each, in firmware/src/control/progress_mpc_{double,float}.cpp.
namespace airtube::solver {
extern template class RiccatiFactorization<double, control::kProgressStates,
                                           control::kProgressInputs, kFlightHorizon>;
extern template class RiccatiFactorization<float, control::kProgressStates,
                                           control::kProgressInputs, kFlightHorizon>;
extern template class DualActiveSetSolver<double, control::kProgressStates,
                                          control::kProgressInputs, kFlightHorizon,
                                          control::kProgressRows, control::kProgressMaxActive>;
extern template class DualActiveSetSolver<float, control::kProgressStates, control::kProgressInputs,
                                          kFlightHorizon, control::kProgressRows,
                                          control::kProgressMaxActive>;
}  // namespace airtube::solver
