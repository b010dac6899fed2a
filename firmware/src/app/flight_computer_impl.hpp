#pragma once
// FlightComputer<Scalar>'s definitions, instantiated once per precision in
// flight_computer_double.cpp and flight_computer_float.cpp.
#include "airtube/firmware/app/flight_computer.hpp"

#include "airtube/firmware/link/route_transfer.hpp"

namespace airtube::app {

template <typename Scalar>
void FlightComputer<Scalar>::init(const Clock& clock, std::uint32_t (*stack_peak)()) {
  clock_ = clock;
  stack_peak_ = stack_peak;
  last_ticks_ = clock_.ticks ? clock_.ticks() : 0;
}

template <typename Scalar>
void FlightComputer<Scalar>::configureSecurity(Security security, const std::uint8_t* key) {
  security_ = security == Security::kSigned && key == nullptr ? Security::kNoKey : security;
  if (security_ == Security::kSigned) key_.set(key);
  auth_.configure(security_ == Security::kSigned ? &key_ : nullptr, link::SenderId::kBridge);
  decoder_.setSequenceCheck(security_ == Security::kInsecure);
  // The first challenge waits for the bridge's first frame: its arrival time is part of the
  // number.
  session_open_ = challenge_due_ = challenged_ = false;
}

template <typename Scalar>
std::uint64_t FlightComputer<Scalar>::sessionNow10us() {
  if (!session_open_) return 0;
  return clock_anchor_10us_ + (nowUs() - clock_anchor_us_) / 10;
}

template <typename Scalar>
void FlightComputer<Scalar>::mixArrival() {
  const std::uint32_t t = clock_.ticks ? clock_.ticks() : 0;
  std::uint8_t b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<std::uint8_t>(t >> (8 * i));
  crypto::Sha256 h;
  h.update(entropy_, sizeof entropy_);
  h.update(b, sizeof b);
  h.finish(entropy_);
}

template <typename Scalar>
void FlightComputer<Scalar>::newNonce() {
  // Keyed, so that nobody without the key can tell the next number from the timings.
  crypto::HmacSha256 h = key_.hmac();
  h.begin();
  static constexpr char kLabel[] = "airtube session";
  h.update(reinterpret_cast<const std::uint8_t*>(kLabel), sizeof kLabel - 1);
  h.update(entropy_, sizeof entropy_);
  std::uint8_t b[12];
  const std::uint64_t now = nowUs();
  for (int i = 0; i < 8; ++i) b[i] = static_cast<std::uint8_t>(now >> (8 * i));
  for (int i = 0; i < 4; ++i) b[8 + i] = static_cast<std::uint8_t>(sessions_opened_ >> (8 * i));
  h.update(b, sizeof b);
  std::uint8_t mac[crypto::kSha256DigestBytes];
  h.finish(mac);
  nonce_ = 0;
  for (int i = 0; i < 8; ++i) nonce_ |= static_cast<std::uint64_t>(mac[i]) << (8 * i);
  if (nonce_ == 0) nonce_ = 1;  // 0 is the bridge's hello
}

template <typename Scalar>
void FlightComputer<Scalar>::onSessionOpen(const link::Frame& f) {
  if (auth_.checkTag(f) != link::AuthVerdict::kAccepted) return;  // counted
  // A new session is offered only to a bridge without one, or locked out of its own: a hello or
  // an old opening played back beside a live bridge changes nothing.
  const bool may_challenge = !session_open_ || nowUs() > last_accept_us_ + kLockedOutUs;
  link::SessionOpenMsg m;
  if (m.decode(f) && m.nonce == 0) {
    challenge_due_ = challenge_due_ || may_challenge;  // the bridge's hello (no number is 0)
    return;
  }
  if (!challenged_ || !m.decode(f) || m.nonce != nonce_) {
    ++stale_opens_;  // an opening of another number: recorded earlier, or a probe
    challenge_due_ = challenge_due_ || may_challenge;
    return;
  }
  session_open_ = true;
  clock_anchor_10us_ = f.timestamp;
  clock_anchor_us_ = nowUs();
  last_accept_us_ = clock_anchor_us_;
  auth_.openSession(f.timestamp);
  tx_time_.restartAt(f.timestamp);  // the bridge's clock may be behind the last session's
  ++sessions_opened_;
  challenge_due_ = false;
  mixArrival();
  newNonce();  // this opening cannot be used again
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::challengeIfDue(std::uint8_t* out, std::size_t capacity) {
  if (security_ != Security::kSigned || !challenge_due_) return 0;
  const std::uint64_t now = nowUs();
  if (challenged_ && now < last_challenge_us_ + static_cast<std::uint64_t>(kControlPeriodUs)) {
    return 0;
  }
  if (!challenged_) newNonce();  // the same number until a session opens with it
  challenged_ = true;
  last_challenge_us_ = now;
  challenge_due_ = !session_open_;  // again a period later until a session opens
  link::SessionChallengeMsg c;
  c.nonce = nonce_;
  c.sessions_opened = sessions_opened_;
  return send(c, out, capacity);
}

template <typename Scalar>
bool FlightComputer<Scalar>::authenticate(const link::Frame& f) {
  if (security_ == Security::kNoKey) {
    ++no_key_drops_;
    return false;
  }
  if (security_ != Security::kSigned) return auth_.check(f, 0) == link::AuthVerdict::kAccepted;
  if (!session_open_) {
    ++no_session_drops_;
    challenge_due_ = true;
    return false;
  }
  const std::uint64_t now_10us = sessionNow10us();
  const link::AuthVerdict v = auth_.check(f, now_10us);
  if (v == link::AuthVerdict::kAccepted) {
    // The clock never runs behind the bridge's: a board timer slower than the bridge's clock
    // (an emulator's, or a crystal's drift) is moved on; a frame dated ahead was refused above
    // past the skew, so no frame moves it by more.
    if (f.timestamp > now_10us) {
      clock_anchor_10us_ = f.timestamp;
      clock_anchor_us_ = nowUs();
    }
    last_accept_us_ = nowUs();
    return true;
  }
  // Refused (counted). The bridge itself locked out (restarted, its clock moved: its frames
  // carry a good tag but a time outside the session) is challenged again; forged frames
  // (unsigned, another key), however many, change nothing.
  const bool bridge_out_of_time =
      v == link::AuthVerdict::kReplay || v == link::AuthVerdict::kOutOfWindow;
  if (bridge_out_of_time && nowUs() > last_accept_us_ + kLockedOutUs) challenge_due_ = true;
  return false;
}

template <typename Scalar>
std::uint64_t FlightComputer<Scalar>::nowUs() {
  // The 32-bit counter wraps (every 171 s at 25 MHz); differences are exact modulo 2^32 as long
  // as it is read more often than that, which the control-period timer guarantees.
  const std::uint32_t t = clock_.ticks ? clock_.ticks() : 0;
  elapsed_ticks_ += static_cast<std::uint32_t>(t - last_ticks_);
  last_ticks_ = t;
  const std::uint64_t hz = clock_.hz ? clock_.hz : 1;
  return elapsed_ticks_ / hz * 1000000u + (elapsed_ticks_ % hz) * 1000000u / hz;
}

template <typename Scalar>
template <typename Msg>
std::size_t FlightComputer<Scalar>::send(const Msg& m, std::uint8_t* out, std::size_t capacity) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  if (n == 0) return 0;
  if (security_ != Security::kSigned) {
    return link::encodeFrame(Msg::kId, tx_seq_++, payload, n, out, capacity);
  }
  // Stamped after everything accepted from the bridge, whose clock is the calendar's.
  tx_time_.atLeast(auth_.lastAccepted());
  return link::encodeSignedFrame(Msg::kId, tx_seq_++, payload, n, key_,
                                 link::SenderId::kFlightComputer, tx_time_.next(0), out, capacity);
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::onBytes(const std::uint8_t* data, std::size_t size,
                                            std::uint8_t* out, std::size_t capacity) {
  std::size_t written = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (!decoder_.push(data[i], frame_)) continue;
    if (security_ == Security::kSigned && (!session_open_ || challenge_due_)) mixArrival();
    if (security_ == Security::kSigned &&
        frame_.id == static_cast<std::uint8_t>(link::MessageId::kSessionOpen)) {
      onSessionOpen(frame_);
      continue;
    }
    const std::uint32_t t0 = clock_.ticks ? clock_.ticks() : 0;
    const bool accepted = authenticate(frame_);
    const std::uint32_t t1 = clock_.ticks ? clock_.ticks() : 0;
    if (!accepted) continue;  // nothing a dropped frame says is acted on; counted
    if (frame_.id == static_cast<std::uint8_t>(link::MessageId::kState)) sign_ticks_ = t1 - t0;
    written += handle(frame_, out + written, capacity - written);
  }
  return written + challengeIfDue(out + written, capacity - written);
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::onTick(std::uint8_t* out, std::size_t capacity) {
  std::size_t written = challengeIfDue(out, capacity);
  CoreCommand c;
  const std::uint64_t now = nowUs();
  if (core_.onTick(now, c)) return written + answer(c, 0, out + written, capacity - written);
  if (have_command_ && now >= last_command_us_ + static_cast<std::uint64_t>(kControlPeriodUs)) {
    last_command_us_ = now;
    ++command_refreshes_;
    written += send(last_command_, out + written, capacity - written);
  }
  return written;
}

template <typename Scalar>
bool FlightComputer<Scalar>::routeMessageAllowed() {
  if (core_.routeUnlocked()) return true;
  ++route_refused_;  // routes are locked while armed or airborne
  return false;
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::handle(const link::Frame& f, std::uint8_t* out,
                                           std::size_t capacity) {
  switch (static_cast<link::MessageId>(f.id)) {
    case link::MessageId::kState: {
      link::StateMsg m;
      if (!m.decode(f)) break;
      StateSample s;
      s.utime_us = m.utime;
      s.boot_id = m.boot_id;
      for (int i = 0; i < 12; ++i) s.x[i] = m.x[i];
      s.on_ground = m.on_ground != 0;
      const std::uint64_t now = nowUs();
      const std::uint32_t t0 = clock_.ticks ? clock_.ticks() : 0;
      CoreCommand c;
      if (!core_.onState(s, now, c)) return 0;  // refused: counted by the core
      const std::uint32_t t1 = clock_.ticks ? clock_.ticks() : 0;
      return answer(c, t1 - t0, out, capacity);
    }
    case link::MessageId::kTelemetry: {
      link::TelemetryMsg m;
      if (!m.decode(f)) break;
      core_.onTelemetry(m.utime, m.armed_mask);
      return 0;
    }
    case link::MessageId::kRouteLimits: {
      link::RouteLimitsMsg m;
      if (!m.decode(f)) break;
      if (routeMessageAllowed()) link::applyLimits(m, staged_);
      return 0;
    }
    case link::MessageId::kRouteStop: {
      link::RouteStopMsg m;
      if (!m.decode(f)) break;
      if (!routeMessageAllowed()) return 0;
      if (!link::applyStop(m, staged_)) break;
      return 0;
    }
    case link::MessageId::kRouteVia: {
      link::RouteViaMsg m;
      if (!m.decode(f)) break;
      if (!routeMessageAllowed()) return 0;
      if (!link::applyVia(m, staged_)) break;
      return 0;
    }
    case link::MessageId::kRouteCommit: {
      link::RouteCommitMsg m;
      if (!m.decode(f)) break;
      return onCommit(m, out, capacity);
    }
    default:
      break;  // ids the firmware only sends, or a payload that did not decode
  }
  ++payloads_rejected_;
  return 0;
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::onCommit(const link::RouteCommitMsg& m, std::uint8_t* out,
                                             std::size_t capacity) {
  link::RouteAckMsg ack;
  ack.precision_bytes = sizeof(Scalar);
  ack.route_crc = link::routeCrc32(staged_, m);
  if (!core_.routeUnlocked()) {
    ++route_refused_;
    ack.result = link::RouteAckMsg::kLocked;
    return send(ack, out, capacity);
  }
  if (ack.route_crc != m.route_crc) {
    ack.result = link::RouteAckMsg::kCrcMismatch;  // a frame was lost: the bridge sends again
    return send(ack, out, capacity);
  }
  staged_.num_stops = m.num_stops;
  control::MpcConfig config;
  config.weights = m.profile == 1 ? control::seedWeights() : control::defaultWeights();
  config.tube_radius_m = m.tube_radius_m;
  config.attitude_limit_deg = m.attitude_limit_deg;
  config.tube_frame = m.tube_frame == 1 ? control::TubeFrame::kPath : control::TubeFrame::kWorld;
  config.controller =
      m.controller == 1 ? control::ControllerKind::kContouring : control::ControllerKind::kTracking;
  const RouteLoad r = core_.loadRoute(staged_, config, m.landing_tolerance_m);
  if (r == RouteLoad::kOk && reset_in_flight_ && !core_.controller().contouring()) {
    core_.rejoinAfterReset(0);  // the states' run began at 0: its mission time goes on
    reset_in_flight_ = false;
  }
  ack.plan_error = static_cast<std::uint8_t>(core_.planError());
  ack.setup_error = static_cast<std::uint8_t>(core_.setupError());
  ack.result = r == RouteLoad::kOk          ? link::RouteAckMsg::kAccepted
               : r == RouteLoad::kPlanError ? link::RouteAckMsg::kPlanError
                                            : link::RouteAckMsg::kSetupError;
  ack.plan_duration_s = core_.plan().durationS();
  return send(ack, out, capacity);
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::answer(const CoreCommand& c, std::uint32_t step_ticks,
                                           std::uint8_t* out, std::size_t capacity) {
  link::StatusMsg status;
  status.state_utime = c.state_utime;
  status.tick_hz = clock_.hz;
  status.precision_bytes = sizeof(Scalar);
  status.step_ticks = c.solved && !c.from_tick ? step_ticks : 0;
  status.rung = static_cast<std::uint8_t>(c.rung);
  status.phase = static_cast<std::uint8_t>(c.phase);
  if (c.solved) {
    status.iterations = static_cast<std::uint16_t>(c.control.iterations);
    status.solver_status = static_cast<std::uint8_t>(c.control.status);
    status.active_state_bounds = static_cast<std::uint16_t>(c.control.active_state_bounds);
  }
  status.flags =
      static_cast<std::uint8_t>((c.control.fallback ? link::StatusMsg::kFallback : 0) |
                                (c.rung == Rung::kPositionHold ? link::StatusMsg::kHolding : 0) |
                                (c.control.input_rejected ? link::StatusMsg::kInputRejected : 0) |
                                (c.from_tick ? link::StatusMsg::kFromTick : 0) |
                                (core_.missionComplete() ? link::StatusMsg::kLanded : 0) |
                                (core_.finished() ? link::StatusMsg::kFinished : 0));
  status.leg = static_cast<std::uint8_t>(c.leg);
  status.stack_peak_bytes = stack_peak_ ? stack_peak_() : 0;
  const link::LinkCounters& lc = decoder_.counters();
  status.rx_dropped = lc.bad_crc + lc.bad_length + lc.unknown_id + lc.out_of_order +
                      payloads_rejected_ + route_refused_;
  const std::uint32_t refused = core_.intakeCounters().refused() + core_.counters().no_route_states;
  status.states_refused = static_cast<std::uint16_t>(refused > 0xFFFF ? 0xFFFF : refused);
  status.rx_frames_ok = lc.frames_ok;
  const link::AuthCounters& ac = auth_.counters();
  status.auth_dropped = ac.dropped() + no_key_drops_ + no_session_drops_ + stale_opens_;
  status.security = static_cast<std::uint8_t>(security_);
  link::CommandMsg command;
  command.state_utime = c.state_utime;
  for (int i = 0; i < 4; ++i) command.dshot[i] = c.dshot[i];
  command.armed = c.armed ? 1 : 0;
  // The cost of signing, measured on the command and reported with the next status (the
  // status cannot carry the time of its own signing).
  const std::uint32_t t0 = clock_.ticks ? clock_.ticks() : 0;
  std::size_t n = send(command, out, capacity);
  last_command_ = command;
  have_command_ = true;
  last_command_us_ = nowUs();
  const std::uint32_t t1 = clock_.ticks ? clock_.ticks() : 0;
  status.sign_ticks = c.from_tick ? 0 : sign_ticks_ + 2 * (t1 - t0);
  n += send(status, out + n, capacity - n);
  return n;
}

}  // namespace airtube::app
