#pragma once
/// @file
/// The LCM transport's translations between its messages and the firmware's types, in one
/// place: vehicle_state_t <-> the core's StateSample, the core's command -> esc_command_t and
/// controller_status_t. Used by airtube-sim, the flight-computer node and the serial bridge.

#include <cstdint>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/lcm_boolean.hpp"
#include "airtube/hil/message_layout.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {

/// The run id of the LCM boot id (the core compares 32 bits).
inline std::uint32_t runId(std::int64_t boot_id) {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(boot_id) ^
                                    (static_cast<std::uint64_t>(boot_id) >> 32));
}

inline app::StateSample toStateSample(const airtube::vehicle_state_t& m) {
  app::StateSample s;
  s.utime_us = m.utime;
  s.boot_id = runId(m.boot_id);
  for (int i = 0; i < 3; ++i) {
    s.x[i] = m.position_m[i];
    s.x[3 + i] = m.velocity_mps[i];
    s.x[6 + i] = m.euler_rad[i];
    s.x[9 + i] = m.body_rate_radps[i];
  }
  s.on_ground = m.on_ground;
  return s;
}

/// The state vector (position, velocity, Euler angles, rates) into a message.
template <typename Vector>
void fillState(const Vector& x, airtube::vehicle_state_t& m) {
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = x(i);
    m.velocity_mps[i] = x(3 + i);
    m.euler_rad[i] = x(6 + i);
    m.body_rate_radps[i] = x(9 + i);
  }
}

/// The command for the bridge. seq is the step index of the state it answers, so that a
/// command sent again for the same state (a repeat, or the failsafe on the core's own clock)
/// is recognised by a lockstep bridge, which then does not advance its ESCs twice.
inline airtube::esc_command_t toEscCommand(const app::CoreCommand& c, std::int64_t period_us) {
  airtube::esc_command_t m{};
  m.utime = c.state_utime;
  m.seq = c.state_utime / period_us;
  m.state_utime = c.state_utime;
  for (int i = 0; i < 4; ++i) m.dshot[i] = static_cast<std::int16_t>(c.dshot[i]);
  m.armed = lcmBoolean(c.armed);
  m.rung = static_cast<std::int8_t>(c.rung);
  m.phase = static_cast<std::int8_t>(c.phase);
  return m;
}

/// A failsafe step: flying on the ladder's descent or below it (the core enters Rung::kLanded
/// only after Phase::kLanded, so a landed vehicle is never counted).
[[nodiscard]] inline bool isFailsafe(app::Rung rung, app::Phase phase) {
  return rung >= app::Rung::kDescent && rung != app::Rung::kLanded && phase == app::Phase::kFlying;
}

/// The status fields every transport knows from the command (the rest is the caller's).
inline void fillStatus(const app::CoreCommand& c, airtube::controller_status_t& s) {
  s.utime = c.state_utime;
  s.state_utime = c.state_utime;
  s.iterations = c.solved ? c.control.iterations : 0;
  s.solver_status = static_cast<std::int8_t>(c.solved ? static_cast<int>(c.control.status) : 0);
  s.fallback = lcmBoolean(c.control.fallback);
  s.holding = lcmBoolean(c.rung == app::Rung::kPositionHold);
  s.rung = static_cast<std::int8_t>(c.rung);
  s.phase = static_cast<std::int8_t>(c.phase);
  s.motor_lost = static_cast<std::int8_t>(c.motor_lost + 1);
  s.failsafe = lcmBoolean(isFailsafe(c.rung, c.phase));
  s.from_tick = lcmBoolean(c.from_tick);
  s.leg = c.leg;
  s.active_state_bounds = c.solved ? c.control.active_state_bounds : 0;
  for (int i = 0; i < 4; ++i) s.motor_force_cmd_n[i] = c.force_n(i);
}

}  // namespace airtube::hil
