#pragma once
// The few peripherals the image uses on QEMU's netduinoplus2 (STM32F405, Cortex-M4F at
// 168 MHz): USART1 (the serial link; QEMU's first -serial), TIM2 (a 32-bit free-running counter:
// the clock of the control step) and TIM3 (the control-period interrupt). Register layouts from
// the STM32F405 reference manual (RM0090). On the chip the peripherals' clocks must be enabled
// in the RCC first (done below); QEMU does not model the RCC and ignores those writes.
#include <cstdint>

#include "../common/cortex_m.hpp"

namespace airtube::board {

/// RCC clock enables (RM0090 6.3.13/6.3.14).
struct Rcc {
  static constexpr std::uintptr_t kBase = 0x40023800;
  static void enableLinkClocks() {
    reg(kBase + 0x40) |= 0x3u;     // APB1ENR: TIM2EN, TIM3EN
    reg(kBase + 0x44) |= 1u << 4;  // APB2ENR: USART1EN
  }
};

/// USART1 at 0x40011000: SR (bit 5 RXNE, bit 7 TXE), DR, BRR, CR1 (bit 13 UE, bit 5 RXNEIE,
/// bit 3 TE, bit 2 RE).
struct Usart {
  static constexpr std::uintptr_t kBase = 0x40011000;
  static void init() {
    reg(kBase + 0x08) = 0x2D9;  // BRR: 115200 baud at 84 MHz APB2 (QEMU does not time the line)
    reg(kBase + 0x0C) = (1u << 13) | (1u << 5) | (1u << 3) | (1u << 2);
  }
  static bool readable() { return (reg(kBase + 0x00) & (1u << 5)) != 0; }
  static std::uint8_t read() { return static_cast<std::uint8_t>(reg(kBase + 0x04) & 0xFFu); }
  /// Sends one byte; false (byte dropped) when the transmitter stays full for `max_polls`
  /// status reads. A wait without a bound would let a stuck line stop the flight computer.
  static bool write(std::uint8_t byte, std::uint32_t max_polls = 100000) {
    for (std::uint32_t i = 0; i < max_polls; ++i) {
      if ((reg(kBase + 0x00) & (1u << 7)) != 0) {
        reg(kBase + 0x04) = byte;
        return true;
      }
    }
    return false;
  }
};
inline constexpr std::uint32_t kUsart1Irq = 37;
inline constexpr std::uint32_t kTim3Irq = 29;

/// A general-purpose timer (TIM2 at 0x40000000, TIM3 at 0x40000400): CR1 (bit 0 CEN), DIER
/// (bit 0 UIE), SR (bit 0 UIF), EGR (bit 0 UG), CNT, PSC, ARR.
template <std::uintptr_t kBase>
struct GeneralTimer {
  /// QEMU clocks its STM32 timers at 1 GHz of virtual time (on the chip: 84 MHz from APB1).
  static constexpr std::uint32_t kHz = 1000000000;
  static void start(std::uint32_t prescaler, std::uint32_t reload, bool interrupt) {
    reg(kBase + 0x00) = 0;  // stop
    reg(kBase + 0x28) = prescaler;
    reg(kBase + 0x2C) = reload;
    reg(kBase + 0x14) = 1;  // UG: load the prescaler and reload now
    reg(kBase + 0x10) = 0;
    reg(kBase + 0x0C) = interrupt ? 1u : 0u;
    reg(kBase + 0x00) = 1;  // CEN
  }
  static std::uint32_t count() { return reg(kBase + 0x24); }
  static void clearUpdate() { reg(kBase + 0x10) = 0; }
};
using TickTimer = GeneralTimer<0x40000000>;    // TIM2, 32 bits, free running
using PeriodTimer = GeneralTimer<0x40000400>;  // TIM3, the control period

/// The board as the common flight loop sees it (firmware/board/common/flight_loop.hpp).
struct Netduinoplus2Board {
  static constexpr std::uint32_t kTickHz = TickTimer::kHz;
  static constexpr std::uint32_t kSysTickHz = 168000000;  ///< the processor clock
  static void init() {
    Rcc::enableLinkClocks();
    Usart::init();
    TickTimer::start(0, 0xFFFFFFFFu, false);
    // 100 ms: 1 GHz / 10,000 = 100 kHz, 10,000 counts.
    PeriodTimer::start(9999, 9999, true);
    Nvic::enable(kUsart1Irq);
    Nvic::enable(kTim3Irq);
  }
  static std::uint32_t ticks() { return TickTimer::count(); }
  static bool uartWrite(std::uint8_t byte) { return Usart::write(byte); }
};

}  // namespace airtube::board
