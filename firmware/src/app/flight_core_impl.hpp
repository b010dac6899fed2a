#pragma once
// Definitions of FlightCore<Scalar>; included by one translation unit per scalar type.

#include <cmath>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::app {

template <typename Scalar>
double FlightCore<Scalar>::groundIdleForceN() const {
  const double share = config_.ground_idle_throttle;
  return commander_.curve().max_force_n * share * share;  // force = max x^2 (dshot.hpp)
}

template <typename Scalar>
RouteLoad FlightCore<Scalar>::loadRoute(const route::RouteDescription& route,
                                        const control::MpcConfig& mpc, double landing_tolerance_m,
                                        const model::VehicleParams<double>& params) {
  if (!routeUnlocked()) {
    ++counters_.routes_refused;
    return RouteLoad::kLocked;
  }
  phase_ = Phase::kNoRoute;
  rung_ = Rung::kDisarmed;
  setup_error_ = control::SetupError::kOk;
  plan_error_ = plan_.build(route);
  if (plan_error_ != route::PlanError::kOk) return RouteLoad::kPlanError;
  setup_error_ = controller_.setup(params, mpc);
  if (setup_error_ == control::SetupError::kOk) setup_error_ = controller_.prepareRoute(plan_);
  if (setup_error_ != control::SetupError::kOk) return RouteLoad::kSetupError;
  if (!nav_.setup(params, config_.nav)) return RouteLoad::kNavConfig;
  reckoning_.setup(params, kControlPeriodS);
  motor_monitor_.configure(params, config_.motor_monitor, kControlPeriodS);
  lost_motor_ = MotorMonitor::kNone;
  params_ = params;
  landing_tolerance_m_ = landing_tolerance_m > 0 ? landing_tolerance_m : 2.0;
  tube_half_m_ = mpc.tube_radius_m - params.vehicle_width_m / 2;
  intake_.reset();
  commander_.reset();
  phase_ = Phase::kReady;
  rejoining_ = false;
  route_complete_ = false;
  flown_ = false;
  stale_ = false;
  last_valid_t_s_ = -1;
  ground_streak_ = 0;
  last_ = CoreCommand{};
  last_.phase = phase_;
  return RouteLoad::kOk;
}

template <typename Scalar>
void FlightCore<Scalar>::startFlight() {
  controller_.reset();
  controller_.restartProgress(last_t_s_);  // contouring: from the first stop, now
  nav_.reset();
  reckoning_.reset();
  commander_.reset();
  motor_monitor_.reset();
  lost_motor_ = MotorMonitor::kNone;
  phase_ = Phase::kFlying;
  phase_since_s_ = last_t_s_;
  rung_ = Rung::kNominal;
  rung_since_s_ = last_t_s_;
  route_complete_ = false;
  flown_ = true;
  stale_ = false;
  open_loop_s_ = 0;
  for (int i = 0; i < 4; ++i) {
    unarmed_frames_[i] = 0;
    rearm_pending_[i] = false;
  }
}

template <typename Scalar>
bool FlightCore<Scalar>::stateValid(const Eigen::Matrix<double, 12, 1>& x) const {
  return control::stateInRange(x);
}

template <typename Scalar>
bool FlightCore<Scalar>::onGround(const Eigen::Matrix<double, 12, 1>& x) const {
  return x(model::kPosZ) <= config_.touchdown_height_m &&
         x.segment<3>(model::kVelX).norm() <= config_.touchdown_speed_mps;
}

template <typename Scalar>
bool FlightCore<Scalar>::groundKnown() const {
  const double weight_n = 4 * params_.hoverForcePerMotorN();
  return groundConfirmed() && last_.force_n.sum() <= weight_n;
}

template <typename Scalar>
void FlightCore<Scalar>::confirmGround(const Eigen::Matrix<double, 12, 1>& x, bool valid) {
  ground_streak_ = valid && onGround(x) ? ground_streak_ + 1 : 0;
}

template <typename Scalar>
void FlightCore<Scalar>::enterRung(Rung r) {
  if (r == rung_) return;
  rung_ = r;
  rung_since_s_ = last_t_s_;
  if (r == Rung::kPositionHold) ++counters_.holds;
  if (r == Rung::kDescent) ++counters_.descents;
  if (r == Rung::kOpenLoopDescent) {
    ++counters_.open_loop_descents;
    open_loop_s_ = 0;
    open_loop_overrun_ = false;
  }
}

template <typename Scalar>
bool FlightCore<Scalar>::onState(const StateSample& s, std::uint64_t now_us, CoreCommand& out) {
  if (phase_ == Phase::kNoRoute) {
    ++counters_.no_route_states;
    return false;
  }
  // Another run of the state source restarts the flight only on the ground, and the ground is
  // the core's own record, not the new run's claim: a restarted simulator starts on the ground,
  // but zeros with a new run id in the air must not restart a flight whose first act is the
  // arming sequence. In flight the record is the last states flown on the ground with the
  // motors below the weight; the other phases are entered on the ground only.
  Eigen::Matrix<double, model::kNumStates, 1> x;
  for (int i = 0; i < model::kNumStates; ++i) x(i) = s.x[i];
  const bool valid = stateValid(x);
  const bool restart_allowed = valid && onGround(x) && (phase_ != Phase::kFlying || groundKnown());
  const IntakeVerdict v = intake_.offer(s.utime_us, s.boot_id, restart_allowed);
  last_verdict_ = v;
  if (v == IntakeVerdict::kRepeat) {
    answerRepeat(now_us, out);
    return true;
  }
  if (!isNewState(v)) return false;
  if (v == IntakeVerdict::kRestart) restartFlight();
  // The gap is measured from the last fresh state: a repeat (a lockstep source asking again
  // after a pause) shows that the link is back, but not that the gap was short.
  const std::uint64_t previous_rx_us = last_fresh_rx_us_;
  last_rx_us_ = now_us;
  last_fresh_rx_us_ = now_us;
  frozen_ = repeating_ = false;
  // Mission time on the control grid: whole periods since the run's first state.
  const std::int64_t periods = (s.utime_us - intake_.runStartUtime()) / kControlPeriodUs;
  const double t_s = static_cast<double>(periods) * kControlPeriodS;
  if (!valid) ++counters_.invalid_states;
  // After a gap the prediction is the open loop's guess over the whole gap: the first state
  // back is taken as it is (a landing still needs consecutive states on the ground).
  const bool after_gap = stale_;
  if (stale_) resumeAfterGap(valid, t_s, now_us - previous_rx_us);
  if (valid && phase_ == Phase::kFlying) correctNavigation(x, t_s, after_gap);
  step(x, t_s, valid, s.utime_us, out);
  if (valid) {
    reckoning_.anchor(x, t_s, out.force_n);
  } else {
    reckoning_.hold(out.force_n);
  }
  last_ = out;
  return true;
}

template <typename Scalar>
void FlightCore<Scalar>::answerRepeat(std::uint64_t now_us, CoreCommand& out) {
  // A repeat shows the link alive only for a while: a source that sends one state again and
  // again for longer than frozen_limit_s is frozen, as stale as a silent one. The stretch is
  // timed from its first repeat, so that a link back after a silence (the lockstep source
  // asking again for the state it waits on) is taken as alive.
  if (!repeating_) {
    repeating_ = true;
    repeats_since_us_ = now_us;
  }
  const auto frozen_us = static_cast<std::uint64_t>(config_.frozen_limit_s * 1e6);
  if (now_us <= repeats_since_us_ + frozen_us) {
    last_rx_us_ = now_us;
  } else if (!frozen_) {
    frozen_ = true;  // counted once a frozen stretch
    ++counters_.frozen_entries;
  }
  // The answer to that state again; but a frozen stream on the ladder gets the ladder's
  // command, never the nominal one it had before.
  out = frozen_ && stale_ ? last_tick_ : last_;
}

template <typename Scalar>
void FlightCore<Scalar>::restartFlight() {
  // Another run of the state source: the flight starts again from its first state.
  ++counters_.restarts;
  phase_ = Phase::kReady;
  route_complete_ = false;
  flown_ = false;
  last_valid_t_s_ = -1;
}

template <typename Scalar>
void FlightCore<Scalar>::resumeAfterGap(bool valid, double t_s, std::uint64_t gap_us) {
  // States are back after a gap: a short one resumes what was flown, a long one descends.
  stale_ = false;
  const double gap_s = static_cast<double>(gap_us) * 1e-6;
  if (rung_ != Rung::kOpenLoopDescent) return;
  if (valid && gap_s <= config_.stale_resume_s &&
      (rung_before_stale_ == Rung::kNominal || rung_before_stale_ == Rung::kShiftedPlan)) {
    rung_ = rung_before_stale_;
    rung_since_s_ = t_s;
    controller_.reset();  // its prediction and warm start are from before the gap
    ++counters_.stale_recoveries;
  } else {
    enterRung(Rung::kDescent);
  }
}

template <typename Scalar>
void FlightCore<Scalar>::correctNavigation(Eigen::Matrix<double, model::kNumStates, 1>& x,
                                           double t_s, bool after_gap) {
  // The navigation solution is latency_s old: moved on with the last command (not on the
  // ground, where the model would sink it). The jump gate compares it with the MPC's own
  // prediction on the nominal rung and with the core's dead reckoning on every other one; a
  // state on the ground passes without the gate only where the vehicle is expected near it.
  if (!onGround(x)) x = nav_.compensate(x, last_.force_n, controller_.extraAcceleration());
  if (after_gap) {
    nav_.reset();
    return;
  }
  const Eigen::Matrix<double, model::kNumStates, 1>* predicted =
      rung_ == Rung::kNominal ? controller_.prediction()
      : reckoning_.anchored() ? &reckoning_.predictAt(t_s)
                              : nullptr;
  const bool expected_near_ground =
      predicted == nullptr || (*predicted)(model::kPosZ) <= config_.nav.gate_position_m;
  if (!(onGround(x) && expected_near_ground)) x = nav_.gate(x, predicted);
  // The residual against the MPC's own prediction: a motor that delivers less than asked.
  if (rung_ == Rung::kNominal && predicted != nullptr && !onGround(x)) {
    motor_monitor_.onResidual(x, *predicted, last_.force_n);
  }
}

template <typename Scalar>
void FlightCore<Scalar>::step(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid,
                              std::int64_t utime_us, CoreCommand& out) {
  out = CoreCommand{};
  out.state_utime = utime_us;
  out.t_s = t_s;
  bool doubt = motor_monitor_.suspect() != MotorMonitor::kNone;
  for (int i = 0; i < 4; ++i) doubt = doubt || unarmed_frames_[i] > 0;
  telemetry_ = doubt || counters_.steps % static_cast<std::uint32_t>(config_.telemetry_every > 0
                                                                         ? config_.telemetry_every
                                                                         : 1) ==
                            0;
  ++counters_.steps;
  last_t_s_ = t_s;
  confirmGround(x, valid);
  if (valid) {
    last_valid_x_ = x;
    last_valid_t_s_ = t_s;
  }
  if (motor_monitor_.lost() != MotorMonitor::kNone && lost_motor_ == MotorMonitor::kNone) {
    // A motor lost: the route is over; the descent without it is the best left (its rate and
    // allocation: descent_controller.hpp).
    lost_motor_ = motor_monitor_.lost();
    ++counters_.motor_losses;
    if (phase_ == Phase::kFlying && rung_ != Rung::kOpenLoopDescent) enterRung(Rung::kDescent);
  }
  if (descent_verdict_) {
    descent_verdict_ = false;
    if (phase_ == Phase::kFlying &&
        (rung_ == Rung::kNominal || rung_ == Rung::kShiftedPlan || rung_ == Rung::kPositionHold)) {
      ++counters_.descent_verdicts;
      enterRung(Rung::kDescent);
    }
  }
  if (phase_ == Phase::kReady) {
    startFlight();
    // Rejoining in the air: the ESCs are running; stop frames to arm them would cut them.
    if (rejoining_ && valid && !onGround(x)) commander_.assumeArmed(t_s);
    rejoining_ = false;
  }
  switch (phase_) {
    case Phase::kFlying:
      if (rung_ == Rung::kDescent || rung_ == Rung::kOpenLoopDescent) {
        descend(x, t_s, valid, out);
      } else {
        flyRoute(x, t_s, valid, out);
      }
      break;
    case Phase::kGroundIdle:
      // Tracking leaves at the plan's take-off time; contouring after the dwell, counted from
      // its own touchdown.
      if (t_s >= (controller_.contouring() ? departure_s_ : plan_.takeoffTimeS(idle_stop_)) -
                     config_.spool_up_s) {
        // Spool up: the MPC takes the vehicle off the ground from a cold start (whatever it
        // estimated on the ground is not a disturbance of the flight).
        phase_ = Phase::kFlying;
        phase_since_s_ = t_s;
        controller_.reset();
        rung_ = Rung::kNominal;
        rung_since_s_ = t_s;
        flyRoute(x, t_s, valid, out);
      } else {
        idleFrames(t_s, out);
      }
      break;
    case Phase::kLanded:
      if (valid && !onGround(x)) {
        // Not on the ground after all (the landing's states were wrong, or it bounced): the
        // descent again, closed loop, and a landing needs its evidence anew.
        ++counters_.liftoffs_in_landed;
        phase_ = Phase::kFlying;
        phase_since_s_ = t_s;
        enterRung(Rung::kDescent);
        descend(x, t_s, valid, out);
      } else if (t_s - phase_since_s_ >= config_.landed_idle_s - 1e-9 && groundConfirmed()) {
        phase_ = Phase::kDisarmed;
        rung_ = Rung::kDisarmed;
        stopFrames(out);
      } else {
        idleFrames(t_s, out);
      }
      break;
    case Phase::kNoRoute:
    case Phase::kReady:
    case Phase::kDisarmed:
      rung_ = Rung::kDisarmed;
      stopFrames(out);
      break;
  }
  out.phase = phase_;
  out.rung = rung_;
  out.motor_lost = static_cast<std::int8_t>(lost_motor_);
  // Contouring: the leg is the progress's, on the ground too (no clock of the plan's to say it).
  if (controller_.contouring()) out.leg = controller_.progress().leg();
}

template <typename Scalar>
void FlightCore<Scalar>::flyRoute(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid,
                                  CoreCommand& out) {
  const int last = plan_.numStops() - 1;
  const bool contouring = controller_.contouring();
  out.leg = contouring ? controller_.progress().leg() : plan_.sample(t_s).leg;
  // A touchdown at a stop is the landing when the reference is landing there: by the plan's
  // clock (tracking), or by the progress decision (contouring).
  auto landingAt = [&](int stop) {
    return contouring ? controller_.arrivingAt(stop)
                      : t_s >= plan_.landingTimeS(stop) - route::kTouchdownEarlyS &&
                            (stop == last || t_s < plan_.takeoffTimeS(stop) - config_.spool_up_s);
  };
  if (valid && (rung_ == Rung::kNominal || rung_ == Rung::kShiftedPlan)) {
    auto touchedDown = [&](int stop) {
      return route::touchedDownAt(plan_.stop(stop), {x(0), x(1), x(2)}, {x(3), x(4), x(5)},
                                  landing_tolerance_m_, tube_half_m_, config_.touchdown_speed_mps);
    };
    // The ground is taken from consecutive states only (see confirmGround).
    if (groundConfirmed() && landingAt(last) && touchedDown(last)) {
      phase_ = Phase::kLanded;
      phase_since_s_ = t_s;
      route_complete_ = true;
      enterRung(Rung::kLanded);
      idleFrames(t_s, out);
      return;
    }
    for (int i = 1; i < last; ++i) {
      if (groundConfirmed() && landingAt(i) && touchedDown(i)) {
        phase_ = Phase::kGroundIdle;
        phase_since_s_ = t_s;
        idle_stop_ = i;
        departure_s_ = t_s + plan_.limits().dwell_s;
        if (contouring) controller_.scheduleDeparture(i, departure_s_);
        idleFrames(t_s, out);
        return;
      }
    }
  }
  const control::ControlOutput c = controller_.step(x, t_s, plan_);
  out.solved = !c.input_rejected;
  out.control = c;
  if (c.fallback) ++counters_.fallbacks;
  enterRung(c.holding ? Rung::kPositionHold : c.fallback ? Rung::kShiftedPlan : Rung::kNominal);
  bool descend_now = last_valid_t_s_ < 0 || t_s - last_valid_t_s_ > config_.stale_limit_s + 1e-6;
  if (rung_ == Rung::kPositionHold) {
    const int failures_allowed =
        controller_.config().max_consecutive_fallbacks + config_.hold_failures_to_descent;
    descend_now = descend_now || c.consecutive_fallbacks > failures_allowed ||
                  t_s - rung_since_s_ >= config_.hold_max_s - 1e-9;
  }
  if (descend_now) {
    enterRung(Rung::kDescent);
    descend(x, t_s, valid, out);
    return;
  }
  frames(c.motor_force_n, t_s, out);
}

template <typename Scalar>
void FlightCore<Scalar>::descend(const Eigen::Matrix<double, 12, 1>& x, double t_s, bool valid,
                                 CoreCommand& out) {
  const bool fresh_last =
      last_valid_t_s_ >= 0 && t_s - last_valid_t_s_ <= config_.stale_limit_s + 1e-9;
  if (valid || fresh_last) {
    const Eigen::Matrix<double, 12, 1>& xs = valid ? x : last_valid_x_;
    if (rung_ == Rung::kOpenLoopDescent) enterRung(Rung::kDescent);
    if (valid && onGround(xs) && groundConfirmed()) {
      phase_ = Phase::kLanded;
      phase_since_s_ = t_s;
      ++counters_.failsafe_landings;
      enterRung(Rung::kLanded);
      idleFrames(t_s, out);
      return;
    }
    frames(control::descentForces(params_, config_.descent, xs, lost_motor_), t_s, out);
    return;
  }
  enterRung(Rung::kOpenLoopDescent);
  open_loop_s_ += kControlPeriodS;
  openLoop(t_s, out);
}

template <typename Scalar>
void FlightCore<Scalar>::openLoop(double t_s, CoreCommand& out) {
  // No state says where the ground is, so the open loop never ends by itself: past its bound it
  // is counted (once) and flown on, since stopping the motors could be a fall from any height.
  if (open_loop_s_ > config_.open_loop_max_s + 1e-9 && !open_loop_overrun_) {
    open_loop_overrun_ = true;
    ++counters_.open_loop_overruns;
  }
  // The descent law on the dead reckoning: level, slowed, sinking at the descent rate as far as
  // the model is right. With no state flown yet there is nothing to reckon from: level, below
  // the weight.
  const Eigen::Vector4d f =
      reckoning_.anchored()
          ? control::descentForces(params_, config_.descent, reckoning_.predictAt(t_s), lost_motor_)
          : Eigen::Vector4d::Constant(config_.open_loop_share * params_.hoverForcePerMotorN());
  reckoning_.hold(f);
  frames(f, t_s, out);
}

template <typename Scalar>
bool FlightCore<Scalar>::onTick(std::uint64_t now_us, CoreCommand& out) {
  if (phase_ == Phase::kNoRoute || phase_ == Phase::kReady || phase_ == Phase::kDisarmed) {
    return false;
  }
  const auto stale_us = static_cast<std::uint64_t>(config_.stale_limit_s * 1e6);
  if (now_us < last_rx_us_ + stale_us) return false;
  if (!stale_) {
    stale_ = true;
    stale_since_us_ = now_us;
    rung_before_stale_ = rung_;
    ++counters_.stale_entries;
  } else if (now_us < last_tick_us_ + static_cast<std::uint64_t>(kControlPeriodUs)) {
    return false;  // one failsafe command a control period, however often the clock ticks
  }
  last_tick_us_ = now_us;
  const double gap_s = static_cast<double>(now_us - last_rx_us_) * 1e-6;
  // The commander's clock and the dead reckoning run on from the last fresh state (repeats of
  // a frozen stream say nothing of the time that has passed since).
  const double t_s = last_t_s_ + static_cast<double>(now_us - last_fresh_rx_us_) * 1e-6;
  out = CoreCommand{};
  out.state_utime = last_.state_utime;
  out.t_s = last_.t_s;
  out.from_tick = true;
  telemetry_ = false;
  if (phase_ == Phase::kFlying) {
    enterRung(Rung::kOpenLoopDescent);
    open_loop_s_ = static_cast<double>(now_us - stale_since_us_) * 1e-6;
    openLoop(t_s, out);
  } else if (gap_s > config_.ground_disarm_s) {  // on the ground, nobody talking: disarm
    phase_ = Phase::kDisarmed;
    rung_ = Rung::kDisarmed;
    stopFrames(out);
  } else {
    idleFrames(t_s, out);
  }
  out.phase = phase_;
  out.rung = rung_;
  last_tick_ = out;
  return true;
}

template <typename Scalar>
void FlightCore<Scalar>::onTelemetry(std::int64_t utime, std::uint8_t armed_mask) {
  if (phase_ != Phase::kFlying && phase_ != Phase::kGroundIdle && phase_ != Phase::kLanded) return;
  if (utime != last_.state_utime) {
    ++counters_.stale_telemetry;
    return;
  }
  for (int i = 0; i < 4; ++i) {
    const unsigned bit = 1u << i;
    if ((last_.throttle_mask & bit) == 0) continue;  // in its arming sequence: nothing to judge
    if ((armed_mask & bit) != 0) {
      unarmed_frames_[i] = 0;
    } else if (++unarmed_frames_[i] >= config_.rearm_confirm_frames) {
      rearm_pending_[i] = true;  // this ESC alone, at the next command
      unarmed_frames_[i] = 0;
    }
  }
}

template <typename Scalar>
void FlightCore<Scalar>::onMotorTelemetry(std::int64_t utime, const MotorTelemetry& t) {
  if (phase_ != Phase::kFlying || utime != last_.state_utime) return;
  motor_monitor_.onTelemetry(t, last_.force_n);
}

template <typename Scalar>
void FlightCore<Scalar>::frames(const Eigen::Vector4d& f, double t_s, CoreCommand& out) {
  for (int i = 0; i < 4; ++i) {
    if (rearm_pending_[i]) {
      commander_.rearm(i, t_s);
      rearm_pending_[i] = false;
      ++counters_.rearms;
    }
  }
  const esc::EscCommander::Frames fr = commander_.command(f, t_s, telemetry_);
  for (int i = 0; i < 4; ++i) {
    out.dshot[i] = fr.word[i];
    out.force_n(i) = (fr.throttle_mask & (1u << i)) != 0 ? f(i) : 0.0;
  }
  out.armed = fr.armed;
  out.throttle_mask = fr.throttle_mask;
  out.telemetry_request = telemetry_;
}

template <typename Scalar>
void FlightCore<Scalar>::idleFrames(double t_s, CoreCommand& out) {
  frames(Eigen::Vector4d::Constant(groundIdleForceN()), t_s, out);
}

template <typename Scalar>
void FlightCore<Scalar>::stopFrames(CoreCommand& out) {
  const esc::EscCommander::Frames fr = commander_.stop(telemetry_);
  for (int i = 0; i < 4; ++i) out.dshot[i] = fr.word[i];
  out.armed = false;
  out.throttle_mask = 0;
  out.force_n.setZero();
  out.telemetry_request = telemetry_;
}

}  // namespace airtube::app
