#pragma once
/// @file
/// The LCM messages' fixed array sizes (hil/lcmtypes/*.lcm; LCM has no constants an array can
/// be sized by) tied to the firmware constants they carry: a message regenerated with another
/// size, or a firmware constant changed without its message, stops the build here. Code that
/// walks a message's array reads its size from these names, never a literal.

#include <cstddef>
#include <type_traits>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/esc/esc_commander.hpp"
#include "airtube/firmware/link/signature.hpp"
#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/signature_t.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "airtube/world_t.hpp"

namespace airtube::hil {

/// Points of the predicted trajectory in controller_status_t: stages 0..N of the flight MPC.
inline constexpr int kPredictedPoints =
    static_cast<int>(std::extent_v<decltype(controller_status_t::predicted_position_m)>);
static_assert(kPredictedPoints == solver::kFlightTrajectoryPoints,
              "controller_status_t.predicted_position_m holds the horizon's N + 1 stages");
static_assert(std::extent_v<decltype(controller_status_t::predicted_position_m), 1> == 3,
              "controller_status_t.predicted_position_m: x, y, z a stage");
static_assert(std::extent_v<decltype(controller_status_t::motor_force_cmd_n)> ==
                  static_cast<std::size_t>(model::kNumInputs),
              "controller_status_t.motor_force_cmd_n: one force a motor");

static_assert(std::extent_v<decltype(esc_command_t::dshot)> ==
                  static_cast<std::size_t>(esc::kNumEscs),
              "esc_command_t.dshot: one frame an ESC");
static_assert(std::extent_v<decltype(esc_telemetry_t::erpm)> ==
                      static_cast<std::size_t>(esc::kNumEscs) &&
                  std::extent_v<decltype(esc_telemetry_t::armed)> ==
                      static_cast<std::size_t>(esc::kNumEscs),
              "esc_telemetry_t: one entry an ESC");
static_assert(std::extent_v<decltype(motor_forces_t::force_n)> ==
                      static_cast<std::size_t>(esc::kNumEscs) &&
                  std::extent_v<decltype(motor_forces_t::motor_running)> ==
                      static_cast<std::size_t>(esc::kNumEscs),
              "motor_forces_t: one entry a motor");
static_assert(std::extent_v<decltype(world_t::motor_scale)> ==
                      static_cast<std::size_t>(esc::kNumEscs) &&
                  std::extent_v<decltype(world_t::motor_lag_s)> ==
                      static_cast<std::size_t>(esc::kNumEscs),
              "world_t: one entry a motor");
static_assert(std::extent_v<decltype(signature_t::tag)> == link::kTagBytes,
              "signature_t.tag: the truncated HMAC of the signed links");
static_assert(std::extent_v<decltype(truth_t::nav_error)> ==
                  static_cast<std::size_t>(model::kNumStates),
              "truth_t.nav_error: one error a state");
static_assert(std::extent_v<decltype(vehicle_state_t::position_m)> == 3,
              "vehicle_state_t.position_m: x, y, z");
static_assert(std::extent_v<decltype(vehicle_state_t::body_rate_radps)> == 3,
              "vehicle_state_t.body_rate_radps: p, q, r");

}  // namespace airtube::hil
