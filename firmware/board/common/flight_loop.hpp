#pragma once
/// @file
/// The flight computer image's main loop, the same on every board: the firmware's
/// FlightComputer fed from the serial link (bytes the board's UART interrupt puts in a ring,
/// or the emulator's bulk link when the emulator asks for it), its own clock ticked by the
/// board's control-period interrupt. A board supplies (as static members of `Board`):
///   init()               UART (receive interrupt on), tick counter, period timer, NVIC
///   ticks(), kTickHz     a 32-bit counter that counts up, and its rate
///   uartWrite(byte)      false when the transmitter stays full (the byte is dropped)
///   kSysTickHz           the processor clock SysTick counts (the bulk link's poll clock)
/// and calls rxByte() from its UART interrupt and periodElapsed() from its period timer.
/// Everything static; no heap (the link fails if anything asks for one). One image includes
/// this header once.
#include <cstdint>

#include "airtube/firmware/app/flight_computer.hpp"
#include "cortex_m.hpp"
#include "emulator_link.hpp"
#include "key_slot.hpp"

#ifndef AIRTUBE_FW_SCALAR
#define AIRTUBE_FW_SCALAR double
#endif

extern "C" std::uint32_t airtubeStackPeakBytes();

namespace airtube::board {

namespace loop {
#if defined(AIRTUBE_BOARD_PLACES_SOLVER)
/// The tracking solver's workspace, in the section the board's linker script puts in its
/// core-coupled RAM (.ccm, zeroed at start as .bss is). Defined before g_fc, so constructed
/// before the controller that uses it.
[[gnu::section(".ccm")]] inline airtube::solver::FlightSolver<AIRTUBE_FW_SCALAR> g_flight_solver;
#endif
inline airtube::app::FlightComputer<AIRTUBE_FW_SCALAR> g_fc;
inline std::uint8_t g_tx[1024];
// Received bytes: filled by the UART interrupt, emptied by the main loop (single producer,
// single consumer; indices only ever grow, modulo the power-of-two size).
inline constexpr std::uint32_t kRxSize = 1024;
inline volatile std::uint8_t g_rx[kRxSize];
inline volatile std::uint32_t g_rx_head = 0, g_rx_tail = 0;
inline volatile std::uint32_t g_rx_overflow = 0;
inline volatile std::uint32_t g_tick_pending = 0;  // set by the period timer, taken by the loop
inline std::uint32_t g_tx_dropped = 0;             // bytes the link would not take in time
inline BulkLink g_bulk;
inline bool g_use_bulk = false;
inline constexpr std::uint32_t kBulkPollUs = 250;  ///< the bulk link's poll period
/// Kept through a reset (.noinit: neither loaded nor zeroed at start): the word and its
/// complement say the image was in flight when it was reset. Two words, so that a power-on's
/// random RAM is not taken for it.
inline constexpr std::uint32_t kInFlightMarker = 0x21594C46;  // "FLY!"
[[gnu::section(".noinit")]] inline volatile std::uint32_t g_in_flight[2];
/// The same for "this image has booted before": a reset, not a power-on (the emulator's RAM
/// starts zeroed).
inline constexpr std::uint32_t kBootedMarker = 0x544F4F42;  // "BOOT"
[[gnu::section(".noinit")]] inline volatile std::uint32_t g_booted[2];
}  // namespace loop

/// True once per boot, at its start: the image had booted before (a reset); marks this boot.
inline bool bootedBefore() {
  const bool before =
      loop::g_booted[0] == loop::kBootedMarker && loop::g_booted[1] == ~loop::kBootedMarker;
  loop::g_booted[0] = loop::kBootedMarker;
  loop::g_booted[1] = ~loop::kBootedMarker;
  return before;
}

/// The in-flight marker, after every frame or tick handled.
inline void markFlight(bool in_flight) {
  loop::g_in_flight[0] = in_flight ? loop::kInFlightMarker : 0u;
  loop::g_in_flight[1] = in_flight ? ~loop::kInFlightMarker : 0u;
}
inline bool wasInFlight() {
  return loop::g_in_flight[0] == loop::kInFlightMarker &&
         loop::g_in_flight[1] == ~loop::kInFlightMarker;
}

/// From the board's UART receive interrupt: one byte into the ring.
inline void rxByte(std::uint8_t byte) {
  using namespace loop;
  if (g_rx_head - g_rx_tail < kRxSize) {
    g_rx[g_rx_head % kRxSize] = byte;
    g_rx_head = g_rx_head + 1;
  } else {
    g_rx_overflow = g_rx_overflow + 1;  // the link decoder will see a broken frame
  }
}

/// From the board's control-period interrupt: the main loop runs the core's clock (failsafe).
inline void periodElapsed() {
  loop::g_tick_pending = 1;
}

template <typename Board>
void transmit(std::size_t n) {
  using namespace loop;
  if (g_use_bulk) {
    if (!g_bulk.write(g_tx, n)) g_tx_dropped += static_cast<std::uint32_t>(n);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!Board::uartWrite(g_tx[i])) ++g_tx_dropped;
  }
}

template <typename Board>
void runClock() {
  if (loop::g_tick_pending != 0) {
    loop::g_tick_pending = 0;
    transmit<Board>(loop::g_fc.onTick(loop::g_tx, sizeof loop::g_tx));
  }
}

/// The bulk link: every buffer that has arrived, a byte at a time into the application
/// (which answers at most one state a call), each answer sent at once.
template <typename Board>
void serviceBulkLink() {
  static std::uint8_t rx[512];
  for (;;) {
    const std::size_t n = loop::g_bulk.read(rx, sizeof rx);
    if (n == 0) return;
    for (std::size_t i = 0; i < n; ++i) {
      transmit<Board>(loop::g_fc.onBytes(&rx[i], 1, loop::g_tx, sizeof loop::g_tx));
    }
  }
}

template <typename Board>
[[noreturn]] void runFlightComputer() {
  using namespace loop;
  Board::init();
  g_fc.init(airtube::app::Clock{&Board::ticks, Board::kTickHz}, &airtubeStackPeakBytes);
  // A reset in flight (the watchdog's, or the emulator's): the route handed back rejoins it.
  const bool warm = bootedBefore();
  g_fc.setResetInFlight(warm && wasInFlight());
  markFlight(false);
  {
    using Security = airtube::app::FlightComputer<AIRTUBE_FW_SCALAR>::Security;
    ProvisionedKey k = readKeySlot();
    g_fc.configureSecurity(k.signed_link ? Security::kSigned
                           : k.insecure  ? Security::kInsecure
                                         : Security::kNoKey,
                           k.signed_link ? k.key : nullptr);
    for (std::uint8_t& b : k.key) b = 0;  // the keyed hash states are all that is kept
  }
  g_use_bulk = bulkLinkRequested() && g_bulk.open(warm);
  if (g_use_bulk) {
    constexpr std::uint32_t poll_ticks = Board::kSysTickHz / 1000000u * kBulkPollUs;
    for (;;) {
      // Sleep until the poll clock or the period timer; poll with the poll clock stopped.
      SysTick::start(poll_ticks);
      __asm volatile("cpsid i" ::: "memory");
      if (g_tick_pending == 0) __asm volatile("wfi" ::: "memory");
      __asm volatile("cpsie i" ::: "memory");
      SysTick::stop();
      serviceBulkLink<Board>();
      runClock<Board>();
      markFlight(g_fc.inFlight());
    }
  }
  for (;;) {
    // Sleep until a byte arrives (interrupts masked around the check, so none is missed):
    // on the board this saves power, under QEMU it lets the emulator service the UART.
    __asm volatile("cpsid i" ::: "memory");
    if (g_rx_head == g_rx_tail && g_tick_pending == 0) __asm volatile("wfi" ::: "memory");
    __asm volatile("cpsie i" ::: "memory");
    while (g_rx_tail != g_rx_head) {
      const std::uint8_t byte = g_rx[g_rx_tail % kRxSize];
      g_rx_tail = g_rx_tail + 1;
      transmit<Board>(g_fc.onBytes(&byte, 1, g_tx, sizeof g_tx));
    }
    runClock<Board>();
    markFlight(g_fc.inFlight());
  }
}

}  // namespace airtube::board

#if defined(AIRTUBE_BOARD_PLACES_SOLVER)
/// The image's one tracking solver (control/mpc_controller.hpp), of the image's precision.
airtube::solver::FlightSolver<AIRTUBE_FW_SCALAR>& airtube::control::placedFlightSolver(
    AIRTUBE_FW_SCALAR /*precision_tag*/) {
  return airtube::board::loop::g_flight_solver;
}
#endif
