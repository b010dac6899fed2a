#pragma once
/// @file
/// What every Cortex-M board of airtube shares: register access, the NVIC's interrupt enable
/// and the SysTick timer (the bulk link's poll clock), from the ARMv7-M architecture manual.
#include <cstdint>

namespace airtube::board {

inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

/// Nested vectored interrupt controller: enable one external interrupt.
struct Nvic {
  static void enable(std::uint32_t irq) { reg(0xE000E100u + 4u * (irq / 32u)) = 1u << (irq % 32u); }
};

/// SysTick on the processor clock. Stopped while bytes are handled, so that a control step's
/// instruction count is the same on the bulk link as on the UART.
struct SysTick {
  static constexpr std::uintptr_t kBase = 0xE000E010;
  static void start(std::uint32_t period_ticks) {
    reg(kBase + 0x04) = period_ticks - 1;  // RVR (24 bits)
    reg(kBase + 0x08) = 0;                 // CVR
    reg(kBase + 0x00) = 0x7;               // CSR: processor clock, interrupt, enable
  }
  static void stop() { reg(kBase + 0x00) = 0; }
};

}  // namespace airtube::board
