#pragma once
// The few peripherals the image uses on mps2-an500: CMSDK APB UART0 (the serial link) and CMSDK
// timer 0 (the clock of the control step; QEMU has no DWT cycle counter). Register layouts from
// the CMSDK APB peripheral documentation.
#include <cstdint>

#include "../common/cortex_m.hpp"

namespace airtube::board {

/// CMSDK APB UART0 at 0x40004000: DATA, STATE (bit 0 TX full, bit 1 RX full), CTRL (bit 0 TX
/// enable, bit 1 RX enable), BAUDDIV (>= 16).
struct Uart {
  static constexpr std::uintptr_t kBase = 0x40004000;
  static void init() {
    reg(kBase + 0x10) = 16;   // BAUDDIV: any value >= 16 (QEMU does not time the line)
    reg(kBase + 0x08) = 0xB;  // TX and RX enabled, RX interrupt enabled
  }
  static void clearRxInterrupt() { reg(kBase + 0x0C) = 0x2; }
  static bool readable() { return (reg(kBase + 0x04) & 0x2u) != 0; }
  static std::uint8_t read() { return static_cast<std::uint8_t>(reg(kBase + 0x00) & 0xFFu); }
  /// Sends one byte; false (byte dropped) when the transmitter stays full for `max_polls`
  /// status reads. A wait without a bound would let a stuck line stop the flight computer.
  static bool write(std::uint8_t byte, std::uint32_t max_polls = 100000) {
    for (std::uint32_t i = 0; i < max_polls; ++i) {
      if ((reg(kBase + 0x04) & 0x1u) == 0) {
        reg(kBase + 0x00) = byte;
        return true;
      }
    }
    return false;
  }
};

inline constexpr std::uint32_t kUart0RxIrq = 0;  ///< mps2-an500: UART0 RX is IRQ 0 (TX is 1)
inline constexpr std::uint32_t kTimer1Irq =
    9;  ///< mps2-an500: CMSDK timer 1 is IRQ 9 (timer 0 is 8)

/// CMSDK timer 0 at 0x40000000: a 32-bit down counter at the 25 MHz system clock.
struct Timer {
  static constexpr std::uintptr_t kBase = 0x40000000;
  static constexpr std::uint32_t kHz = 25000000;
  static void init() {
    reg(kBase + 0x00) = 0;           // CTRL: stop
    reg(kBase + 0x08) = 0xFFFFFFFF;  // RELOAD
    reg(kBase + 0x04) = 0xFFFFFFFF;  // VALUE
    reg(kBase + 0x00) = 0x1;         // CTRL: enable
  }
  /// Counts up (the complement of the down counter); differences are exact modulo 2^32.
  static std::uint32_t ticks() { return ~reg(kBase + 0x04); }
};

/// CMSDK timer 1 at 0x40001000: the control-period interrupt that drives the firmware's own
/// clock (the failsafe runs on it when states stop arriving).
struct PeriodTimer {
  static constexpr std::uintptr_t kBase = 0x40001000;
  static void init(std::uint32_t period_ticks) {
    reg(kBase + 0x00) = 0;             // CTRL: stop
    reg(kBase + 0x08) = period_ticks;  // RELOAD
    reg(kBase + 0x04) = period_ticks;  // VALUE
    reg(kBase + 0x00) = 0x9;           // CTRL: enable, interrupt enable
  }
  static void clearInterrupt() { reg(kBase + 0x0C) = 0x1; }
};

/// The board as the common flight loop sees it (firmware/board/common/flight_loop.hpp).
struct Mps2Board {
  static constexpr std::uint32_t kTickHz = Timer::kHz;
  static constexpr std::uint32_t kSysTickHz = 25000000;  ///< the processor clock
  static void init() {
    Uart::init();
    Timer::init();
    PeriodTimer::init(Timer::kHz / 10);  // 100 ms
    Nvic::enable(kUart0RxIrq);
    Nvic::enable(kTimer1Irq);
  }
  static std::uint32_t ticks() { return Timer::ticks(); }
  static bool uartWrite(std::uint8_t byte) { return Uart::write(byte); }
};

}  // namespace airtube::board
