#include "airtube/firmware/link/link_messages.hpp"

#include <cmath>

namespace airtube::link {
namespace {

bool finite(double v) {
  return std::isfinite(v);
}
bool opened(const Frame& f, MessageId id) {
  return f.id == static_cast<std::uint8_t>(id);
}

}  // namespace

std::size_t StateMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(utime);
  w.u32(boot_id);
  for (double v : x) w.f64(v);
  w.u8(on_ground);
  return w.ok() ? w.size() : 0;
}
bool StateMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  StateMsg m;
  m.utime = r.i64();
  m.boot_id = r.u32();
  for (double& v : m.x) v = r.f64();
  m.on_ground = r.u8();
  if (!r.done()) return false;
  for (double v : m.x) {
    if (!finite(v)) return false;
  }
  *this = m;
  return true;
}

std::size_t CommandMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(state_utime);
  for (std::uint16_t v : dshot) w.u16(v);
  w.u8(armed);
  return w.ok() ? w.size() : 0;
}
bool CommandMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  CommandMsg m;
  m.state_utime = r.i64();
  for (std::uint16_t& v : m.dshot) v = r.u16();
  m.armed = r.u8();
  if (!r.done()) return false;
  *this = m;
  return true;
}

std::size_t StatusMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(state_utime);
  w.u32(step_ticks);
  w.u32(tick_hz);
  w.u16(iterations);
  w.u8(solver_status);
  w.u8(flags);
  w.u32(stack_peak_bytes);
  w.u32(rx_dropped);
  w.u16(active_state_bounds);
  w.u8(leg);
  w.u8(precision_bytes);
  w.u8(rung);
  w.u8(phase);
  w.u16(states_refused);
  w.u32(rx_frames_ok);
  w.u32(auth_dropped);
  w.u32(sign_ticks);
  w.u8(security);
  return w.ok() ? w.size() : 0;
}
bool StatusMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  StatusMsg m;
  m.state_utime = r.i64();
  m.step_ticks = r.u32();
  m.tick_hz = r.u32();
  m.iterations = r.u16();
  m.solver_status = r.u8();
  m.flags = r.u8();
  m.stack_peak_bytes = r.u32();
  m.rx_dropped = r.u32();
  m.active_state_bounds = r.u16();
  m.leg = r.u8();
  m.precision_bytes = r.u8();
  m.rung = r.u8();
  m.phase = r.u8();
  m.states_refused = r.u16();
  m.rx_frames_ok = r.u32();
  m.auth_dropped = r.u32();
  m.sign_ticks = r.u32();
  m.security = r.u8();
  if (!r.done() || m.security > 2) return false;
  *this = m;
  return true;
}

std::size_t TelemetryMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(utime);
  w.u8(armed_mask);
  return w.ok() ? w.size() : 0;
}
bool TelemetryMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  TelemetryMsg m;
  m.utime = r.i64();
  m.armed_mask = r.u8();
  if (!r.done() || m.armed_mask > 0x0F) return false;
  *this = m;
  return true;
}

std::size_t SessionChallengeMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(static_cast<std::int64_t>(nonce));  // the 8 bytes, little-endian
  w.u32(sessions_opened);
  return w.ok() ? w.size() : 0;
}
bool SessionChallengeMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  SessionChallengeMsg m;
  m.nonce = static_cast<std::uint64_t>(r.i64());
  m.sessions_opened = r.u32();
  if (!r.done()) return false;
  *this = m;
  return true;
}

std::size_t SessionOpenMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.i64(static_cast<std::int64_t>(nonce));
  return w.ok() ? w.size() : 0;
}
bool SessionOpenMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  SessionOpenMsg m;
  m.nonce = static_cast<std::uint64_t>(r.i64());
  if (!r.done()) return false;
  *this = m;
  return true;
}

std::size_t RouteLimitsMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.f64(cruise_altitude_m);
  w.f64(cruise_speed_mps);
  w.f64(max_accel_mps2);
  w.f64(max_climb_mps);
  w.f64(dwell_s);
  w.f64(drag_per_mass_1pm);
  w.f64(forecast_wind_east_mps);
  w.f64(forecast_wind_north_mps);
  w.f64(tilt_limit_deg);
  w.f64(tilt_margin_deg);
  return w.ok() ? w.size() : 0;
}
bool RouteLimitsMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  RouteLimitsMsg m;
  m.cruise_altitude_m = r.f64();
  m.cruise_speed_mps = r.f64();
  m.max_accel_mps2 = r.f64();
  m.max_climb_mps = r.f64();
  m.dwell_s = r.f64();
  m.drag_per_mass_1pm = r.f64();
  m.forecast_wind_east_mps = r.f64();
  m.forecast_wind_north_mps = r.f64();
  m.tilt_limit_deg = r.f64();
  m.tilt_margin_deg = r.f64();
  if (!r.done()) return false;
  // (The ranges are the plan's to check: RoutePlan::build refuses what it cannot fly.)
  const double v[] = {
      m.cruise_altitude_m, m.cruise_speed_mps,  m.max_accel_mps2,         m.max_climb_mps,
      m.dwell_s,           m.drag_per_mass_1pm, m.forecast_wind_east_mps, m.forecast_wind_north_mps,
      m.tilt_limit_deg,    m.tilt_margin_deg};
  for (double x : v) {
    if (!finite(x)) return false;
  }
  *this = m;
  return true;
}

std::size_t RouteStopMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.u8(index);
  w.f64(x_m);
  w.f64(y_m);
  std::uint8_t len = 0;
  while (len < kNameBytes - 1 && name[len] != '\0') ++len;
  w.u8(len);
  for (int i = 0; i < kNameBytes; ++i) w.u8(i < len ? static_cast<std::uint8_t>(name[i]) : 0);
  return w.ok() ? w.size() : 0;
}
bool RouteStopMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  RouteStopMsg m;
  m.index = r.u8();
  m.x_m = r.f64();
  m.y_m = r.f64();
  const std::uint8_t len = r.u8();
  // One byte string per name: printable ASCII up to the length, zeros after it, as the encoder
  // writes it. Anything else is refused, so a stop's name (and the route's checksum over it)
  // never carries bytes past its end.
  bool canonical = true;
  for (int i = 0; i < kNameBytes; ++i) {
    const std::uint8_t byte = r.u8();
    canonical = canonical && (i < len ? (byte >= 0x20 && byte <= 0x7e) : byte == 0);
    m.name[i] = static_cast<char>(byte);
  }
  if (!r.done() || len > kNameBytes - 1 || !canonical || !finite(m.x_m) || !finite(m.y_m))
    return false;
  *this = m;
  return true;
}

std::size_t RouteViaMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.u8(stop);
  w.u8(via);
  w.f64(x_m);
  w.f64(y_m);
  w.f64(z_m);
  return w.ok() ? w.size() : 0;
}
bool RouteViaMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  RouteViaMsg m;
  m.stop = r.u8();
  m.via = r.u8();
  m.x_m = r.f64();
  m.y_m = r.f64();
  m.z_m = r.f64();
  if (!r.done() || !finite(m.x_m) || !finite(m.y_m) || !finite(m.z_m)) return false;
  *this = m;
  return true;
}

std::size_t RouteCommitMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.u8(num_stops);
  w.u8(
      static_cast<std::uint8_t>((profile & 1) | ((tube_frame & 1) << 1) | ((controller & 1) << 2)));
  w.f64(tube_radius_m);
  w.f64(attitude_limit_deg);
  w.f64(landing_tolerance_m);
  w.u32(route_crc);
  return w.ok() ? w.size() : 0;
}
bool RouteCommitMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  RouteCommitMsg m;
  m.num_stops = r.u8();
  const std::uint8_t options = r.u8();
  m.profile = options & 1;
  m.tube_frame = (options >> 1) & 1;
  m.controller = (options >> 2) & 1;
  m.tube_radius_m = r.f64();
  m.attitude_limit_deg = r.f64();
  m.landing_tolerance_m = r.f64();
  m.route_crc = r.u32();
  // Bits 3-7 of the options are not defined: a frame that sets one is not ours.
  if (!r.done() || options > 7 || !finite(m.tube_radius_m) || !finite(m.attitude_limit_deg) ||
      !finite(m.landing_tolerance_m)) {
    return false;
  }
  *this = m;
  return true;
}

std::size_t RouteAckMsg::encode(std::uint8_t* buf, std::size_t capacity) const {
  PayloadWriter w(buf, capacity);
  w.u8(result);
  w.u8(plan_error);
  w.u8(setup_error);
  w.f64(plan_duration_s);
  w.u8(precision_bytes);
  w.u32(route_crc);
  return w.ok() ? w.size() : 0;
}
bool RouteAckMsg::decode(const Frame& f) {
  if (!opened(f, kId)) return false;
  PayloadReader r(f.payload, f.size);
  RouteAckMsg m;
  m.result = r.u8();
  m.plan_error = r.u8();
  m.setup_error = r.u8();
  m.plan_duration_s = r.f64();
  m.precision_bytes = r.u8();
  m.route_crc = r.u32();
  if (!r.done() || m.result > kSetupError) return false;
  *this = m;
  return true;
}

}  // namespace airtube::link
