#include "airtube/hil/frame_translate.hpp"
#include "airtube/hil/lcm_boolean.hpp"

#include <cmath>
#include <limits>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/hil/lcm_translate.hpp"

namespace airtube::hil {

bool toStateFrame(const airtube::vehicle_state_t& m, link::StateMsg& out) {
  const app::StateSample sample = toStateSample(m);
  link::StateMsg s;
  s.utime = sample.utime_us;
  s.boot_id = sample.boot_id;
  for (int i = 0; i < 12; ++i) s.x[i] = sample.x[i];
  s.on_ground = sample.on_ground ? 1 : 0;
  for (double v : s.x) {
    if (!std::isfinite(v)) return false;
  }
  out = s;
  return true;
}

airtube::esc_command_t toEscCommand(const link::CommandMsg& c) {
  app::CoreCommand core;
  core.state_utime = c.state_utime;
  for (int i = 0; i < 4; ++i) core.dshot[i] = c.dshot[i];
  core.armed = c.armed != 0;
  return toEscCommand(core, app::kControlPeriodUs);
}

StepCost stepCost(const link::StatusMsg& st, const InstructionClock& clock) {
  const double ns_per_tick = 1e9 / static_cast<double>(st.tick_hz ? st.tick_hz : 1);
  const double ns_per_instruction = static_cast<double>(1 << clock.icount_shift);
  StepCost cost;
  cost.instructions = st.step_ticks * ns_per_tick / ns_per_instruction;
  cost.estimated_us = cost.instructions * clock.cycles_per_instruction / clock.cpu_hz * 1e6;
  cost.sign_instructions = st.sign_ticks * ns_per_tick / ns_per_instruction;
  return cost;
}

airtube::controller_status_t toControllerStatus(const link::StatusMsg& st, const StepCost& cost,
                                                bool contouring) {
  airtube::controller_status_t s{};
  s.utime = st.state_utime;
  s.state_utime = st.state_utime;
  s.solve_us = cost.estimated_us;
  s.iterations = st.iterations;
  s.solver_status = static_cast<std::int8_t>(st.solver_status);
  s.fallback = lcmBoolean((st.flags & link::StatusMsg::kFallback) != 0);
  s.holding = lcmBoolean((st.flags & link::StatusMsg::kHolding) != 0);
  s.landed = lcmBoolean((st.flags & link::StatusMsg::kLanded) != 0);
  s.from_tick = lcmBoolean((st.flags & link::StatusMsg::kFromTick) != 0);
  s.rung = static_cast<std::int8_t>(st.rung);
  s.phase = static_cast<std::int8_t>(st.phase);
  s.failsafe =
      lcmBoolean(isFailsafe(static_cast<app::Rung>(st.rung), static_cast<app::Phase>(st.phase)));
  s.states_refused = st.states_refused;
  s.leg = st.leg;
  if (contouring) {
    for (int i = 0; i < 3; ++i) {
      s.reference_position_m[i] = std::numeric_limits<double>::quiet_NaN();
      s.reference_velocity_mps[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  s.active_state_bounds = st.active_state_bounds;
  s.messages_dropped = st.rx_dropped;
  s.step_instructions = static_cast<std::int64_t>(cost.instructions);
  s.stack_peak_bytes = static_cast<std::int32_t>(st.stack_peak_bytes);
  return s;
}

}  // namespace airtube::hil
