#include "airtube/firmware/app/flight_computer.hpp"

#include <cmath>

namespace airtube::app {

template <typename Scalar>
void FlightComputer<Scalar>::init(const Clock& clock, std::uint32_t (*stack_peak)()) {
  clock_ = clock;
  stack_peak_ = stack_peak;
}

template <typename Scalar>
template <typename Msg>
std::size_t FlightComputer<Scalar>::send(const Msg& m, std::uint8_t* out, std::size_t capacity) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  if (n == 0) return 0;
  return link::encodeFrame(Msg::kId, tx_seq_++, payload, n, out, capacity);
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::onBytes(const std::uint8_t* data, std::size_t size,
                                            std::uint8_t* out, std::size_t capacity) {
  std::size_t written = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (decoder_.push(data[i], frame_)) written += handle(frame_, out + written, capacity - written);
  }
  return written;
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::handle(const link::Frame& f, std::uint8_t* out,
                                           std::size_t capacity) {
  switch (static_cast<link::MessageId>(f.id)) {
    case link::MessageId::kState: {
      link::StateMsg m;
      if (!m.decode(f)) break;
      return onState(m, out, capacity);
    }
    case link::MessageId::kTelemetry: {
      link::TelemetryMsg m;
      if (!m.decode(f)) break;
      // An ESC that is not armed although it was sent throttle lost its arming: re-arm.
      if (m.utime == last_command_.state_utime && last_command_.armed && m.armed_mask != 0x0F) {
        rearm_ = true;
      }
      return 0;
    }
    case link::MessageId::kRouteLimits: {
      link::RouteLimitsMsg m;
      if (!m.decode(f)) break;
      route_.limits.cruise_altitude_m = m.cruise_altitude_m;
      route_.limits.cruise_speed_mps = m.cruise_speed_mps;
      route_.limits.max_accel_mps2 = m.max_accel_mps2;
      route_.limits.max_climb_mps = m.max_climb_mps;
      route_.limits.dwell_s = m.dwell_s;
      route_ready_ = false;
      return 0;
    }
    case link::MessageId::kRouteStop: {
      link::RouteStopMsg m;
      if (!m.decode(f) || m.index >= route::kMaxStops) break;
      route_.stop[m.index] = route::Point3{m.x_m, m.y_m, 0};
      for (int c = 0; c < 48; ++c) route_.stop_name[m.index][c] = m.name[c];
      route_.num_via[m.index] = 0;
      route_ready_ = false;
      return 0;
    }
    case link::MessageId::kRouteVia: {
      link::RouteViaMsg m;
      if (!m.decode(f) || m.stop >= route::kMaxStops || m.via >= route::kMaxViaPerLeg) break;
      route_.via[m.stop][m.via] = route::Point3{m.x_m, m.y_m, m.z_m};
      if (route_.num_via[m.stop] < m.via + 1) route_.num_via[m.stop] = m.via + 1;
      route_ready_ = false;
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
  route_.num_stops = m.num_stops;
  link::RouteAckMsg ack;
  ack.precision_bytes = sizeof(Scalar);
  ack.plan_error = static_cast<std::uint8_t>(plan_.build(route_));
  control::MpcConfig config;
  config.weights = m.profile == 1 ? control::seedWeights() : control::defaultWeights();
  config.tube_radius_m = m.tube_radius_m;
  config.attitude_limit_deg = m.attitude_limit_deg;
  ack.setup_error =
      static_cast<std::uint8_t>(controller_.setup(model::VehicleParams<double>(), config));
  ack.plan_duration_s = plan_.durationS();
  landing_tolerance_m_ = m.landing_tolerance_m > 0 ? m.landing_tolerance_m : 2.0;
  route_ready_ = ack.plan_error == 0 && ack.setup_error == 0;
  last_utime_ = -1;
  landed_ = false;
  steps_ = 0;
  commander_.reset();
  return send(ack, out, capacity);
}

template <typename Scalar>
std::size_t FlightComputer<Scalar>::onState(const link::StateMsg& m, std::uint8_t* out,
                                            std::size_t capacity) {
  if (!route_ready_) {
    ++payloads_rejected_;
    return 0;
  }
  if (m.utime == last_utime_) {  // asked again: the same answer, no second solve
    if (landed_) return send(last_status_, out, capacity);
    std::size_t n = send(last_command_, out, capacity);
    n += send(last_status_, out + n, capacity - n);
    return n;
  }
  if (m.utime < last_utime_) {
    ++payloads_rejected_;
    return 0;
  }
  last_utime_ = m.utime;
  const std::int64_t period_us = 100000;
  const double t_s = static_cast<double>(m.utime / period_us) * 0.1;
  Eigen::Matrix<double, 12, 1> x;
  for (int i = 0; i < 12; ++i) x(i) = m.x[i];

  link::StatusMsg status;
  status.state_utime = m.utime;
  status.tick_hz = clock_.hz;
  status.precision_bytes = sizeof(Scalar);
  link::CommandMsg command;
  command.state_utime = m.utime;
  if (t_s >= plan_.landingTimeS(plan_.numStops() - 1) &&
      route::landedAt(plan_.stop(plan_.numStops() - 1), {m.x[0], m.x[1], m.x[2]},
                      {m.x[3], m.x[4], m.x[5]}, landing_tolerance_m_)) {
    landed_ = true;
    const esc::EscCommander::Frames frames = commander_.stop();
    for (int i = 0; i < 4; ++i) command.dshot[i] = frames.word[i];
    status.flags = link::StatusMsg::kLanded;
  } else {
    if (rearm_) {
      commander_.reset();
      rearm_ = false;
    }
    const std::uint32_t t0 = clock_.ticks ? clock_.ticks() : 0;
    const control::ControlOutput result = controller_.step(x, t_s, plan_);
    const esc::EscCommander::Frames frames =
        commander_.command(result.motor_force_n, t_s, /*telemetry=*/steps_ % 10 == 0);
    const std::uint32_t t1 = clock_.ticks ? clock_.ticks() : 0;
    ++steps_;
    status.step_ticks = t1 - t0;
    status.iterations = static_cast<std::uint16_t>(result.iterations);
    status.solver_status = static_cast<std::uint8_t>(result.status);
    status.flags = static_cast<std::uint8_t>((result.fallback ? link::StatusMsg::kFallback : 0) |
                                             (result.holding ? link::StatusMsg::kHolding : 0) |
                                             (result.input_rejected ? link::StatusMsg::kInputRejected : 0));
    status.active_state_bounds = static_cast<std::uint16_t>(result.active_state_bounds);
    status.leg = static_cast<std::uint8_t>(plan_.sample(t_s).leg);
    for (int i = 0; i < 4; ++i) command.dshot[i] = frames.word[i];
    command.armed = frames.armed ? 1 : 0;
  }
  status.stack_peak_bytes = stack_peak_ ? stack_peak_() : 0;
  const link::LinkCounters& c = decoder_.counters();
  status.rx_dropped = c.bad_crc + c.bad_length + c.unknown_id + c.out_of_order + payloads_rejected_;
  status.rx_frames_ok = c.frames_ok;
  last_command_ = command;
  last_status_ = status;
  if (landed_) return send(status, out, capacity);  // the flight is over: no command, as on LCM
  std::size_t n = send(command, out, capacity);
  n += send(status, out + n, capacity - n);
  return n;
}

template class FlightComputer<double>;
template class FlightComputer<float>;

}  // namespace airtube::app
