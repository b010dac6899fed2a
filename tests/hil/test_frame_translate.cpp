// The serial bridge's translations (frame_translate.hpp) on buffers: an LCM state into a STATE
// frame and back, a board's COMMAND as the LCM flight computer would publish it, a STATUS with
// its instruction count, time estimate and failsafe flag.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/link/serial_frame.hpp"
#include "airtube/hil/frame_translate.hpp"
#include "airtube/hil/lcm_translate.hpp"

using namespace airtube;

TEST_CASE("an LCM state becomes the STATE frame the board decodes, NaN never", "[serial]") {
  airtube::vehicle_state_t m{};
  m.utime = 1234500000;
  m.boot_id = 0x0123456789ABCDEFLL;
  for (int i = 0; i < 3; ++i) {
    m.position_m[i] = 100.0 * (i + 1) + 0.125;
    m.velocity_mps[i] = -1.5 * (i + 1);
    m.euler_rad[i] = 0.01 * (i + 1);
    m.body_rate_radps[i] = -0.002 * (i + 1);
  }
  m.on_ground = false;
  link::StateMsg s;
  REQUIRE(hil::toStateFrame(m, s));
  std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
  const std::size_t size = s.encode(payload, sizeof payload);
  const std::size_t n =
      link::encodeFrame(link::MessageId::kState, 7, payload, size, frame, sizeof frame);
  link::FrameDecoder decoder;
  link::Frame f;
  bool decoded = false;
  for (std::size_t i = 0; i < n; ++i) decoded = decoder.push(frame[i], f) || decoded;
  REQUIRE(decoded);
  link::StateMsg back;
  REQUIRE(back.decode(f));
  CHECK(back.utime == m.utime);
  CHECK(back.boot_id == hil::runId(m.boot_id));  // the core's 32-bit run id, as over LCM
  for (int i = 0; i < 3; ++i) {
    CHECK(back.x[i] == m.position_m[i]);
    CHECK(back.x[3 + i] == m.velocity_mps[i]);
    CHECK(back.x[6 + i] == m.euler_rad[i]);
    CHECK(back.x[9 + i] == m.body_rate_radps[i]);
  }
  CHECK(back.on_ground == 0);
  m.velocity_mps[1] = NAN;
  link::StateMsg refused;
  refused.utime = -1;
  CHECK_FALSE(hil::toStateFrame(m, refused));
  CHECK(refused.utime == -1);  // untouched
}

TEST_CASE("a board's COMMAND is published as the LCM flight computer publishes the core's",
          "[serial]") {
  link::CommandMsg c;
  c.state_utime = 37 * app::kControlPeriodUs;
  c.dshot[0] = 1100;
  c.dshot[1] = 1201;
  c.dshot[2] = 1302;
  c.dshot[3] = 1403;
  c.armed = 1;
  const airtube::esc_command_t m = hil::toEscCommand(c);
  app::CoreCommand core;
  core.state_utime = c.state_utime;
  for (int i = 0; i < 4; ++i) core.dshot[i] = c.dshot[i];
  core.armed = true;
  const airtube::esc_command_t lcm = hil::toEscCommand(core, app::kControlPeriodUs);
  CHECK(m.seq == 37);  // the step: a repeat for the same state is recognised as one
  CHECK(m.utime == lcm.utime);
  CHECK(m.seq == lcm.seq);
  CHECK(m.state_utime == lcm.state_utime);
  for (int i = 0; i < 4; ++i) CHECK(m.dshot[i] == lcm.dshot[i]);
  CHECK(m.armed == lcm.armed);
}

TEST_CASE("a board's STATUS gives its instructions, time estimate and failsafe", "[serial]") {
  link::StatusMsg st;
  st.state_utime = 5 * app::kControlPeriodUs;
  st.step_ticks = 25000;  // 1 ms of a 25 MHz clock: 10^6 instructions at 1 ns each
  st.tick_hz = 25000000;
  st.sign_ticks = 250;
  st.iterations = 3;
  st.flags = link::StatusMsg::kFallback | link::StatusMsg::kFromTick;
  st.rung = static_cast<std::uint8_t>(app::Rung::kDescent);
  st.phase = static_cast<std::uint8_t>(app::Phase::kFlying);
  st.leg = 1;
  st.stack_peak_bytes = 9000;
  hil::InstructionClock clock;  // shift 0, 1.5 cycles an instruction, 480 MHz
  const hil::StepCost cost = hil::stepCost(st, clock);
  CHECK(cost.instructions == Approx(1e6));
  CHECK(cost.sign_instructions == Approx(1e4));
  CHECK(cost.estimated_us == Approx(1e6 * 1.5 / 480e6 * 1e6));
  clock.icount_shift = 1;  // 2 ns an instruction: half as many
  CHECK(hil::stepCost(st, clock).instructions == Approx(5e5));
  airtube::controller_status_t s = hil::toControllerStatus(st, cost, false);
  CHECK(s.state_utime == st.state_utime);
  CHECK(s.solve_us == cost.estimated_us);
  CHECK(s.step_instructions == 1000000);
  CHECK(s.fallback);
  CHECK(s.from_tick);
  CHECK_FALSE(s.landed);
  CHECK(s.failsafe);
  CHECK(s.leg == 1);
  CHECK(s.stack_peak_bytes == 9000);
  CHECK(s.reference_position_m[0] == 0);
  st.rung = static_cast<std::uint8_t>(app::Rung::kPositionHold);
  CHECK_FALSE(hil::toControllerStatus(st, cost, false).failsafe);
  st.rung = static_cast<std::uint8_t>(app::Rung::kDescent);
  st.phase = static_cast<std::uint8_t>(app::Phase::kLanded);
  CHECK_FALSE(hil::toControllerStatus(st, cost, false).failsafe);
  s = hil::toControllerStatus(st, cost, true);  // contouring: the reference is the board's
  CHECK(std::isnan(s.reference_position_m[2]));
  CHECK(std::isnan(s.reference_velocity_mps[0]));
}
