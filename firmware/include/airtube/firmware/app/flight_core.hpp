#pragma once
/// @file
/// The flight computer's behaviour, written once for every board and transport: state intake
/// (time, sequence and run checks), route load and lock, arming per ESC, take-off, landing,
/// dwell at ground idle, the failsafe ladder, the telemetry cadence and the control period.
/// The Cortex-M7 image (serial link), the LCM adapter (airtube-fc) and the in-process flight
/// (airtube-fly) are thin transports around it: they translate their messages into the calls
/// below and send what comes back.
///
/// Time: mission time t_s is the state's own time since the first state of its run, on the
/// control grid (kControlPeriodUs). The transport's clock (`now_us`, monotonic) is used only to
/// notice that states have stopped arriving (onTick).
///
/// The failsafe ladder (docs/flight-core.md "The failsafe ladder" has the table):
///   nominal -> shifted plan (solve not optimal) -> position hold (10 in a row) -> descent
///   (closed loop on fresh state; without, open loop: the descent law on the core's own dead
///   reckoning) -> landed -> disarmed.
///
/// Evidence rules: the ground is never taken from one state. A landing (route or failsafe)
/// needs `ground_confirm_states` consecutive states on the ground; the disarm after it needs
/// every state of the idle on the ground too; a restart of the state source needs the core's
/// own record of the vehicle on the ground with the motors below its weight; the open-loop
/// descent never disarms (past its bound it says so, counts, and keeps descending). A state
/// stream that only repeats itself for longer than `frozen_limit_s` is stale.
/// No heap; one object, constructed statically.

#include <cstdint>

#include "airtube/firmware/app/dead_reckoning.hpp"
#include "airtube/firmware/app/motor_monitor.hpp"
#include "airtube/firmware/app/nav_filter.hpp"
#include "airtube/firmware/app/state_intake.hpp"
#include "airtube/firmware/control/control_period.hpp"
#include "airtube/firmware/control/descent_controller.hpp"
#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/esc/esc_commander.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace airtube::app {

/// The one control period of the flight computer (control/control_period.hpp).
using control::kControlPeriodS;
using control::kControlPeriodUs;

/// Where the flight is.
enum class Phase : std::uint8_t {
  kNoRoute = 0,  ///< nothing to fly: motors stopped, states refused
  kReady,        ///< route loaded, on the ground, disarmed: the first state starts the flight
  kFlying,       ///< the route (the arming at its start included) or the failsafe ladder
  kGroundIdle,   ///< on the ground at an intermediate stop: idle throttle until the spool-up
  kLanded,       ///< on the ground at the end (route or failsafe): idle, then disarmed
  kDisarmed,     ///< motors stopped; another route or a restart of the state source flies again
};
const char* toString(Phase p);

/// The rung of the failsafe ladder the last command came from.
enum class Rung : std::uint8_t {
  kNominal = 0,      ///< optimal MPC solve
  kShiftedPlan,      ///< the previous optimal plan, shifted (the solve was not optimal)
  kPositionHold,     ///< MPC holding the position where the last plan put the vehicle
  kDescent,          ///< closed-loop descent (descent_controller.hpp) on fresh state
  kOpenLoopDescent,  ///< no fresh state: level, less than m g, for a bounded time
  kLanded,           ///< on the ground: ground idle
  kDisarmed,         ///< motors stopped
};
const char* toString(Rung r);

/// A vehicle state as any transport delivers it.
struct StateSample {
  std::int64_t utime_us = 0;  ///< the source's time of the state
  std::uint32_t boot_id = 0;  ///< the source's run id (changes at each start of the source)
  double x[12] = {};          ///< position m, velocity m/s, roll pitch yaw rad, rates rad/s
  bool on_ground = false;
};

/// Tunables of the core (defaults are what every transport flies; docs/flight-core.md lists them).
struct CoreConfig {
  StateIntake::Config intake;
  double stale_limit_s = 0.3;         ///< no state for this long (transport clock): failsafe
  double stale_resume_s = 2.0;        ///< a shorter gap resumes the route; a longer one descends
  double hold_max_s = 10.0;           ///< position hold at most this long, then the descent
  int hold_failures_to_descent = 10;  ///< failed solves in a row in the hold: the descent
  /// Thrust of the open-loop descent, share of m g per motor, when no state was flown yet
  /// (nothing to dead-reckon from): level, below the weight.
  double open_loop_share = 0.97;
  /// The open-loop descent's expected longest time: past it the core counts an overrun (the
  /// vehicle may still be airborne: it never disarms) and keeps flying the descent law.
  double open_loop_max_s = 30.0;
  /// Repeats of the last state keep the link alive this long, from the first of them (ten
  /// periods); a stream frozen for longer is stale.
  double frozen_limit_s = 1.0;
  /// Consecutive states on the ground that make a landing, and that a restart needs.
  int ground_confirm_states = 3;
  double touchdown_height_m = route::kTouchdownHeightM;  ///< on the ground: below this ...
  double touchdown_speed_mps = route::kLandedSpeedMps;   ///< ... and slower than this
  double landed_idle_s = 1.0;          ///< ground idle after the last landing, then disarmed
  double ground_idle_throttle = 0.05;  ///< ground idle: this share of the throttle range
  double spool_up_s = 1.0;             ///< the MPC takes over this long before a take-off
  double ground_disarm_s = 5.0;        ///< on the ground without states this long: disarmed
  int rearm_confirm_frames = 3;        ///< telemetry frames that must show an ESC unarmed
  int telemetry_every = 10;            ///< telemetry request cadence (steps); every step on doubt
  control::DescentConfig descent;
  MotorMonitorConfig motor_monitor;  ///< a stopped or failing motor (motor_monitor.hpp)
  NavFilterConfig nav;  ///< latency compensation and jump gate of the navigation solution
};

/// What the core answers: the frames to send and why.
struct CoreCommand {
  std::int64_t state_utime = 0;  ///< the state answered (source time, us)
  double t_s = 0;                ///< mission time of that state
  std::uint16_t dshot[4] = {0, 0, 0, 0};
  bool armed = false;              ///< all four frames carry throttle
  std::uint8_t throttle_mask = 0;  ///< bit i: ESC i gets throttle
  bool telemetry_request = false;
  /// Forces the frames ask for (N): the controller's force where an ESC gets throttle, 0 where
  /// it gets a stop. What a plant without ESC model applies.
  Eigen::Vector4d force_n = Eigen::Vector4d::Zero();
  Phase phase = Phase::kNoRoute;
  Rung rung = Rung::kDisarmed;
  bool solved = false;     ///< an MPC QP was solved for this command
  bool from_tick = false;  ///< sent on the core's own clock (no fresh state)
  int leg = 0;
  /// The motor (0..3) found lost (motor_monitor.hpp): the vehicle flies the descent without it.
  /// -1: none.
  std::int8_t motor_lost = -1;
  control::ControlOutput control;  ///< valid when `solved`
};

/// Counters of everything the core refused or did out of the ordinary.
struct CoreCounters {
  std::uint32_t steps = 0;            ///< states flown (not repeats)
  std::uint32_t invalid_states = 0;   ///< NaN or out of range (flown as a fallback)
  std::uint32_t no_route_states = 0;  ///< refused: no route
  std::uint32_t routes_refused = 0;   ///< route loads refused (armed or airborne)
  std::uint32_t stale_telemetry = 0;  ///< telemetry not for the last command
  std::uint32_t rearms = 0;           ///< single-ESC re-arms
  std::uint32_t stale_entries = 0, stale_recoveries = 0;
  std::uint32_t fallbacks = 0, holds = 0, descents = 0, open_loop_descents = 0;
  std::uint32_t failsafe_landings = 0, restarts = 0;
  std::uint32_t frozen_entries = 0;      ///< repeats refused as alive (frozen stream)
  std::uint32_t open_loop_overruns = 0;  ///< open-loop descents past open_loop_max_s
  std::uint32_t liftoffs_in_landed = 0;  ///< airborne states while landed: back to the descent
  std::uint32_t motor_losses = 0;        ///< motors found lost in flight
  std::uint32_t descent_verdicts = 0;    ///< descents on a verdict from outside (descendOnVerdict)
};

enum class RouteLoad : std::uint8_t {
  kOk = 0,
  kLocked,      ///< refused: armed or airborne
  kPlanError,   ///< the plan does not build (see planError())
  kSetupError,  ///< the controller does not set up (see setupError())
  kNavConfig,   ///< the navigation filter's settings (CoreConfig::nav) are out of range
};
const char* toString(RouteLoad r);

template <typename Scalar>
class FlightCore {
 public:
  explicit FlightCore(const CoreConfig& config = {}) : config_(config), intake_(config.intake) {}
  /// Replaces the tunables (before a route is loaded; the object is too big to copy around).
  void configure(const CoreConfig& config) {
    config_ = config;
    intake_ = StateIntake(config.intake);
  }

  /// Back to the power-on state (no route, disarmed): what a reboot of the flight computer
  /// does. No transport calls it; tests and the in-process flight between flights do.
  void powerOnReset() {
    phase_ = Phase::kNoRoute;
    rung_ = Rung::kDisarmed;
    intake_.reset();
    commander_.reset();
    last_ = CoreCommand{};
    stale_ = frozen_ = repeating_ = false;
    ground_streak_ = 0;
    reckoning_.reset();
    route_complete_ = flown_ = false;
    rejoining_ = false;
    descent_verdict_ = false;
    motor_monitor_.reset();
    lost_motor_ = MotorMonitor::kNone;
  }

  /// Loads a route and the controller's configuration; refused while armed or airborne.
  [[nodiscard]] RouteLoad loadRoute(
      const route::RouteDescription& route, const control::MpcConfig& mpc,
      double landing_tolerance_m,
      const model::VehicleParams<double>& params = model::VehicleParams<double>());
  /// After loadRoute: this computer was reset in flight (its reset cause said so) and rejoins
  /// the run of states under way since `run_start_utime`. Its first state flies at that run's
  /// mission time; airborne, with the ESCs taken as armed (no arming sequence of stop frames
  /// in the air). Tracking only: the contouring progress has no clock to rejoin at.
  void rejoinAfterReset(std::int64_t run_start_utime) {
    intake_.joinRunStartedAt(run_start_utime);
    rejoining_ = true;
  }
  /// True when a route may be loaded now (not armed, not airborne).
  [[nodiscard]] bool routeUnlocked() const {
    return phase_ == Phase::kNoRoute || phase_ == Phase::kReady || phase_ == Phase::kDisarmed;
  }

  /// A state from the transport, received at now_us (transport clock). Returns true when `out`
  /// holds a command to send: a fresh state flown, or a repeat answered again.
  [[nodiscard]] bool onState(const StateSample& s, std::uint64_t now_us, CoreCommand& out);
  /// The transport's own clock, at least once a period. Returns true when `out` holds a command
  /// to send because states have stopped (the failsafe on the core's clock): at most one a
  /// control period.
  [[nodiscard]] bool onTick(std::uint64_t now_us, CoreCommand& out);
  /// ESC telemetry answering the command for state utime: which ESCs report armed.
  void onTelemetry(std::int64_t utime, std::uint8_t armed_mask);
  /// A verdict from outside this computer: a hot standby's command selector found the two
  /// computers disagreeing with neither shown healthy. From the next state the core flies the
  /// failsafe descent (a rung already below it stays).
  void descendOnVerdict() { descent_verdict_ = true; }
  /// The same frame's speeds and currents, for the motor monitor (after the armed mask).
  void onMotorTelemetry(std::int64_t utime, const MotorTelemetry& t);
  /// The motor found lost (0..3), or MotorMonitor::kNone.
  [[nodiscard]] int lostMotor() const { return lost_motor_; }

  Phase phase() const { return phase_; }
  Rung rung() const { return rung_; }
  /// Disarmed after landing at the route's last stop.
  [[nodiscard]] bool missionComplete() const {
    return phase_ == Phase::kDisarmed && route_complete_;
  }
  /// The flight is over (disarmed), completed or not.
  [[nodiscard]] bool finished() const { return phase_ == Phase::kDisarmed && flown_; }
  const CoreCounters& counters() const { return counters_; }
  /// Navigation solutions replaced by the prediction, and re-syncs (nav_filter.hpp).
  const NavFilterCounters& navCounters() const { return nav_.counters(); }
  const IntakeCounters& intakeCounters() const { return intake_.counters(); }
  [[nodiscard]] IntakeVerdict lastVerdict() const { return last_verdict_; }
  const CoreCommand& lastCommand() const { return last_; }
  const route::RoutePlan& plan() const { return plan_; }
  [[nodiscard]] route::PlanError planError() const { return plan_error_; }
  [[nodiscard]] control::SetupError setupError() const { return setup_error_; }
  const control::MpcController<Scalar>& controller() const { return controller_; }
  control::MpcController<Scalar>& controller() { return controller_; }
  const CoreConfig& config() const { return config_; }
  /// Ground idle force per motor (N): what the idle throttle makes.
  double groundIdleForceN() const;

 private:
  void startFlight();
  /// onState for a state already flown: the last answer again, or the ladder's once frozen.
  void answerRepeat(std::uint64_t now_us, CoreCommand& out);
  /// onState for another run of the state source: the flight starts again.
  void restartFlight();
  /// onState for the first fresh state after a gap of gap_us: resume or descend.
  void resumeAfterGap(bool valid, double t_s, std::uint64_t gap_us);
  /// onState in flight: x moved on by the latency and gated against the prediction.
  void correctNavigation(Eigen::Matrix<double, model::kNumStates, 1>& x, double t_s,
                         bool after_gap);
  void step(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid, std::int64_t utime_us,
            CoreCommand& out);
  void flyRoute(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid, CoreCommand& out);
  void descend(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid, CoreCommand& out);
  void openLoop(double t_s, CoreCommand& out);
  void enterRung(Rung r);
  /// Fills the frames of `out` for forces f at mission time t_s (throttle, idle or stop).
  void frames(const Eigen::Vector4d& f, double t_s, CoreCommand& out);
  void idleFrames(double t_s, CoreCommand& out);
  void stopFrames(CoreCommand& out);
  [[nodiscard]] bool onGround(const Eigen::Matrix<double, 12, 1>& x) const;
  /// The core's own record of the vehicle on the ground: the last ground_confirm_states states
  /// flown on it and the motors below its weight since.
  [[nodiscard]] bool groundKnown() const;
  /// Counts x towards the ground record (a state off the ground, or invalid, clears it).
  void confirmGround(const Eigen::Matrix<double, 12, 1>& x, bool valid);
  /// ground_confirm_states consecutive states flown on the ground, the last one included.
  [[nodiscard]] bool groundConfirmed() const {
    return ground_streak_ >= config_.ground_confirm_states;
  }
  [[nodiscard]] bool stateValid(const Eigen::Matrix<double, 12, 1>& x) const;

  CoreConfig config_;
  StateIntake intake_;
  route::RoutePlan plan_;
  control::MpcController<Scalar> controller_;
  esc::EscCommander commander_;
  model::VehicleParams<double> params_;
  double landing_tolerance_m_ = 2.0;
  double tube_half_m_ = 49.0;
  route::PlanError plan_error_ = route::PlanError::kOk;
  control::SetupError setup_error_ = control::SetupError::kOk;
  Phase phase_ = Phase::kNoRoute;
  Rung rung_ = Rung::kDisarmed;
  Rung rung_before_stale_ = Rung::kNominal;
  CoreCommand last_;
  CoreCounters counters_;
  NavFilter nav_;
  DeadReckoning reckoning_;
  MotorMonitor motor_monitor_;
  int lost_motor_ = MotorMonitor::kNone;
  CoreCommand last_tick_;  ///< the last command sent on the core's clock
  int ground_streak_ = 0;  ///< consecutive valid states flown on the ground
  IntakeVerdict last_verdict_ = IntakeVerdict::kAccepted;
  Eigen::Matrix<double, 12, 1> last_valid_x_ = Eigen::Matrix<double, 12, 1>::Zero();
  double last_valid_t_s_ = -1;          ///< mission time of the last valid state; -1: none
  double last_t_s_ = 0;                 ///< mission time of the last state flown
  std::uint64_t last_rx_us_ = 0;        ///< transport time of the last state (fresh or repeat)
  std::uint64_t last_fresh_rx_us_ = 0;  ///< transport time of the last fresh state
  std::uint64_t stale_since_us_ = 0;
  std::uint64_t last_tick_us_ = 0;  ///< transport time of the last failsafe command
  bool stale_ = false;
  bool frozen_ = false;                 ///< repeats beyond frozen_limit_s: no longer taken as alive
  bool repeating_ = false;              ///< repeats since the last fresh state
  std::uint64_t repeats_since_us_ = 0;  ///< transport time of the first of them
  bool open_loop_overrun_ = false;      ///< this open-loop descent is past open_loop_max_s
  double rung_since_s_ = 0;             ///< mission time the current rung began
  double open_loop_s_ = 0;              ///< open-loop descent time used (bounded)
  double phase_since_s_ = 0;            ///< mission time the current phase began
  int idle_stop_ = 0;                   ///< the stop of the ground idle
  double departure_s_ = 0;  ///< contouring: the take-off from idle_stop_ (touchdown + dwell)
  int unarmed_frames_[4] = {0, 0, 0, 0};
  bool rearm_pending_[4] = {false, false, false, false};
  bool telemetry_ = false;  ///< this command asks for telemetry
  bool route_complete_ = false, flown_ = false;
  bool rejoining_ = false;        ///< rejoinAfterReset: the first state is taken in flight
  bool descent_verdict_ = false;  ///< descendOnVerdict: not yet flown
};

extern template class FlightCore<double>;
extern template class FlightCore<float>;

}  // namespace airtube::app
