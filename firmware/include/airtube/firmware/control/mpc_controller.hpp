#pragma once
/// @file
/// The MPC path follower: every control period it builds the CFTOC QP over N = 35 from the linear
/// model, the reference window (N + 1 points of the plan at t, t + Ts, ...) and the tube, solves
/// it warm-started from the last step, and returns the first motor forces.
///
/// Positions in the QP are relative to the vehicle (x_0 has zero position), which keeps the
/// numbers small in float. Robustness (see docs/seed-paper.md "The controller"):
///  - a state or time that is not finite or out of range is rejected: the step is a fallback;
///  - a solve that is not optimal (iteration cap, numerical failure, working set full) falls back
///    to the previous optimal plan shifted by the steps since it was computed;
///  - after `max_consecutive_fallbacks` fallbacks in a row the controller holds: the reference
///    is frozen at the vehicle's position with zero velocity until reset(); while a hold solve
///    fails too, the command is the hover trim (m g / 4 on each motor).
/// No heap; everything lives in the object (construct it once, statically).

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/control/mpc_config.hpp"
#include "airtube/firmware/control/progress_mpc.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"
#include "airtube/firmware/route/route_plan.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"

namespace airtube::control {

enum class SetupError : std::uint8_t {
  kOk = 0,
  kBadParams,     ///< vehicle parameters invalid
  kBadWeights,    ///< a weight negative or not finite, or r_force not positive
  kBadTube,       ///< tube radius not above half the vehicle width, or weights not positive
  kBadPeriod,     ///< ts_s not positive
  kFactorFailed,  ///< the Riccati factorisation failed
  kBadProgress,   ///< contouring: a progress setting out of range (progressConfigValid)
  kBadPath,       ///< contouring: the plan does not make a path (ProgressPath::build)
};
const char* toString(SetupError error);

/// Bounds on a measured state that the boundary accepts (beyond them the estimate is broken):
/// |position| <= 1e7 m, |velocity| <= 1e3 m/s, |angle| <= 10 rad, |rate| <= 100 rad/s, all finite.
[[nodiscard]] bool stateInRange(const Eigen::Matrix<double, 12, 1>& x);

#if defined(AIRTUBE_BOARD_PLACES_SOLVER)
/// Where a board puts the tracking solver's workspace in a memory of its own (the STM32F405's
/// core-coupled RAM, which no DMA reaches), the image defines the one of its precision
/// (firmware/board/common/flight_loop.hpp) and its one controller uses that solver. Everywhere
/// else the solver is a member of the controller, as everything else is.
solver::FlightSolver<float>& placedFlightSolver(float precision_tag);
solver::FlightSolver<double>& placedFlightSolver(double precision_tag);
#endif

/// What one step produced.
struct ControlOutput {
  Eigen::Vector4d motor_force_n = Eigen::Vector4d::Zero();
  solver::SolveStatus status = solver::SolveStatus::kNumericalFailure;
  int iterations = 0;
  int working_set_size = 0;
  int active_state_bounds = 0;
  int saturated_soft = 0;
  double max_soft_violation_m = 0;  ///< largest predicted violation of a soft bound
  double kkt_max = 0;               ///< largest KKT residual of the returned solution
  bool fallback = false;            ///< the command is from the shifted plan (or trim)
  bool input_rejected = false;      ///< the state or time was rejected at the boundary
  bool holding = false;             ///< the controller is in hold
  int consecutive_fallbacks = 0;
  /// Contouring: how the progress decision ended (ProgressStatus) and its solver passes.
  std::uint8_t progress_status = 0;
  int progress_iterations = 0;
};

template <typename Scalar>
class MpcController {
 public:
  using Qp = solver::FlightQp<Scalar>;
  using Solver = solver::FlightSolver<Scalar>;
  using State = Eigen::Matrix<double, 12, 1>;
  static constexpr int kHorizon = solver::kFlightHorizon;

  /// Checks the configuration, builds the model and factors the QP. Must succeed before step().
  [[nodiscard]] SetupError setup(const model::VehicleParams<double>& params,
                                 const MpcConfig& config);

  /// Contouring: builds the path of `plan` (which must outlive the flight) and restarts the
  /// progress at the route's start. Tracking: nothing to do. Call after setup().
  [[nodiscard]] SetupError prepareRoute(const route::RoutePlan& plan);
  [[nodiscard]] bool contouring() const {
    return config_.controller == ControllerKind::kContouring;
  }
  /// Contouring: the progress back at the route's start, leaving it at depart_at_s.
  void restartProgress(double depart_at_s) { progress_.restart(depart_at_s); }
  /// Contouring: the progress may leave stop `stop` (where it rests) at depart_at_s.
  void scheduleDeparture(int stop, double depart_at_s) {
    progress_.scheduleDeparture(stop, depart_at_s);
  }
  /// Contouring: the reference rests within 1 m of landing at `stop` (or on it), and no
  /// departure from it is scheduled: a touchdown there is the landing.
  [[nodiscard]] bool arrivingAt(int stop) const { return progress_.arrivingAt(stop, kArriveM); }
  const ProgressMpc<Scalar>& progress() const { return progress_; }
  static constexpr double kArriveM = 1.0;

  /// One control period at time t_s with the measured state x.
  ControlOutput step(const State& x, double t_s, const route::RoutePlan& plan);

  /// Forgets the warm start, the plan and the hold.
  void reset();

  const Qp& qp() const { return qp_; }
  const Solver& solver() const { return solver_; }
  /// Predicted position of stage k of the last optimal solve, absolute (m).
  Eigen::Vector3d predictedPosition(int k) const;
  /// Reference point of stage k of the last step, absolute (m).
  Eigen::Vector3d referencePosition(int k) const { return ref_position_.col(k); }
  /// Reference velocity of stage k of the last step (m/s).
  Eigen::Vector3d referenceVelocity(int k) const { return ref_velocity_.col(k); }
  [[nodiscard]] bool holding() const { return holding_; }
  /// Estimated acceleration disturbance (m/s^2, world frame).
  const Eigen::Vector3d& disturbance() const { return disturbance_; }
  /// What the model adds to its linear dynamics now (m/s^2): the disturbance estimate and the
  /// drag feed-forward of the first stage.
  Eigen::Vector3d extraAcceleration() const {
    return disturbance_ + drag_feedforward_.col(0).template cast<double>();
  }
  /// The model's prediction of the next state (from the last state flown and the command
  /// returned for it); null when there is none (no optimal solve since the last reset or
  /// fallback).
  const Eigen::Matrix<double, 12, 1>* prediction() const {
    return have_prediction_ ? &predicted_next_ : nullptr;
  }
  const MpcConfig& config() const { return config_; }

 private:
  void buildQp(const State& x, double t_s, const route::RoutePlan& plan);
  ControlOutput fallback(ControlOutput out);
  /// step: the disturbance estimate from the error of the last prediction.
  void updateDisturbance(const State& x);
  /// step: the drag feed-forward and the estimated disturbance in the QP's affine terms.
  void addFeedForward(const route::RoutePlan& plan);
  /// step: the input and attitude targets that cancel the steady disturbance.
  void addOffsetFreeTargets();
  /// step: the solve's counts and KKT residuals into out.
  void reportSolve(ControlOutput& out) const;
  /// step: an optimal solve becomes the plan and the command.
  void acceptSolution(const State& x, ControlOutput& out);
  void predictNext(const State& x, const Eigen::Vector4d& u);
  [[nodiscard]] bool stateAcceptable(const State& x, double t_s) const;

#if defined(AIRTUBE_BOARD_PLACES_SOLVER)
  Solver& solver_ = placedFlightSolver(Scalar{});
#else
  Solver solver_;
#endif
  Qp qp_;
  ProgressMpc<Scalar> progress_;
  MpcConfig config_;
  model::VehicleParams<double> params_;
  Eigen::Matrix<Scalar, 12, 1> q_diag_;  ///< diagonal of Q
  Eigen::Matrix<double, 4, kHorizon> plan_u_ = Eigen::Matrix<double, 4, kHorizon>::Zero();
  Eigen::Matrix<double, 3, kHorizon + 1> ref_position_ =
      Eigen::Matrix<double, 3, kHorizon + 1>::Zero();
  Eigen::Matrix<double, 3, kHorizon + 1> plan_position_ =
      Eigen::Matrix<double, 3, kHorizon + 1>::Zero();
  Eigen::Vector3d hold_point_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_ = Eigen::Vector3d::Zero();
  /// Estimated angular-acceleration disturbance (rad/s^2, body rates), clamped to this.
  Eigen::Vector3d angular_disturbance_ = Eigen::Vector3d::Zero();
  static constexpr double kMaxAngularDisturbanceRadps2 = 0.5;
  static constexpr double kAngularGainShare = 0.1;  ///< of disturbance_gain: slower (below)
  /// The mixer's inverse in the controller's precision (the trim targets, per stage).
  Eigen::Matrix<Scalar, 4, 4> inverse_mixer_ = Eigen::Matrix<Scalar, 4, 4>::Identity();
  /// Reference velocity of the window (m/s) and the drag feed-forward at it (m/s^2, per stage).
  Eigen::Matrix<double, 3, kHorizon + 1> ref_velocity_ =
      Eigen::Matrix<double, 3, kHorizon + 1>::Zero();
  Eigen::Matrix<Scalar, 3, kHorizon> drag_feedforward_ = Eigen::Matrix<Scalar, 3, kHorizon>::Zero();
  Eigen::Matrix<double, 12, 1> predicted_next_ = Eigen::Matrix<double, 12, 1>::Zero();
  bool have_prediction_ = false;
  model::DiscreteLinearModel<double> model_{};
  Eigen::Vector4d hover_n_ = Eigen::Vector4d::Zero();
  int plan_age_ = -1;  ///< steps since the stored plan was computed; -1: none
  int consecutive_fallbacks_ = 0;
  bool holding_ = false;
  bool ready_ = false;
  bool warm_ = false;
};

extern template class MpcController<double>;
extern template class MpcController<float>;

}  // namespace airtube::control
