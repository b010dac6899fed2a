#pragma once
/// @file
/// The serial bridge's translations between the LCM messages and the serial link's frames, in
/// one place and through the LCM node's own (lcm_translate.hpp): an LCM state becomes a STATE
/// frame, a board's COMMAND and STATUS frames become the esc_command_t and controller_status_t
/// that airtube-fc would have published for the same step.

#include <cstdint>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {

/// The STATE frame's fields of an LCM state. False when a value is not finite: such a state
/// is not sent (the board would refuse it).
[[nodiscard]] bool toStateFrame(const airtube::vehicle_state_t& m, link::StateMsg& out);

/// The LCM command of a board's COMMAND: its seq is the step of the state it answers, as the
/// LCM flight computer numbers its commands.
[[nodiscard]] airtube::esc_command_t toEscCommand(const link::CommandMsg& c);

/// How the emulated board's tick counts become instructions and time (docs/bench-rig.md "Bench
/// rig"): QEMU's -icount shift=S gives 2^S ns of virtual time per instruction; the time is an
/// estimate at `cycles_per_instruction` on a processor of `cpu_hz`, not a measurement of silicon.
struct InstructionClock {
  int icount_shift = 0;
  double cycles_per_instruction = 1.5;
  double cpu_hz = 480e6;
};

struct StepCost {
  double instructions = 0;       ///< the control step (QP build and solve)
  double estimated_us = 0;       ///< its time on the processor the image stands for
  double sign_instructions = 0;  ///< checking the state's tag and signing the answer
};

[[nodiscard]] StepCost stepCost(const link::StatusMsg& st, const InstructionClock& clock);

/// The LCM status of a board's STATUS (seq left 0: the caller numbers them). A contouring
/// board's reference is its own and not on the link: NaN.
[[nodiscard]] airtube::controller_status_t toControllerStatus(const link::StatusMsg& st,
                                                              const StepCost& cost,
                                                              bool contouring);

}  // namespace airtube::hil
