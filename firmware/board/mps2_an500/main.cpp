// The flight computer image: the firmware's FlightComputer application on UART0 (or, when the
// emulator asks for it, on the bulk link of emulator_link.hpp), timed by CMSDK timer 0, its own
// clock ticked every control period by CMSDK timer 1. Everything static; no heap (the link
// fails if anything asks for one).
#include "airtube/firmware/app/flight_computer.hpp"
#include "board.hpp"
#include "emulator_link.hpp"
#include "key_slot.hpp"

#ifndef AIRTUBE_FW_SCALAR
#define AIRTUBE_FW_SCALAR double
#endif

extern "C" std::uint32_t airtubeStackPeakBytes();

namespace {
airtube::app::FlightComputer<AIRTUBE_FW_SCALAR> g_fc;
std::uint8_t g_tx[1024];
std::uint32_t ticks() {
  return airtube::board::Timer::ticks();
}

// Received bytes: filled by the UART interrupt, emptied by the main loop (single producer,
// single consumer; indices only ever grow, modulo the power-of-two size).
constexpr std::uint32_t kRxSize = 1024;
volatile std::uint8_t g_rx[kRxSize];
volatile std::uint32_t g_rx_head = 0, g_rx_tail = 0;
volatile std::uint32_t g_rx_overflow = 0;
volatile std::uint32_t g_tick_pending = 0;  // set by the period timer, taken by the main loop
std::uint32_t g_tx_dropped = 0;             // bytes the link would not take in time

airtube::board::BulkLink g_bulk;
bool g_use_bulk = false;

void transmit(std::size_t n) {
  if (g_use_bulk) {
    if (!g_bulk.write(g_tx, n)) g_tx_dropped += static_cast<std::uint32_t>(n);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!airtube::board::Uart::write(g_tx[i])) ++g_tx_dropped;
  }
}

/// The bulk link: every buffer that has arrived, a byte at a time into the application (which
/// answers at most one state a call), each answer sent at once.
void serviceBulkLink() {
  static std::uint8_t rx[512];
  for (;;) {
    const std::size_t n = g_bulk.read(rx, sizeof rx);
    if (n == 0) return;
    for (std::size_t i = 0; i < n; ++i) transmit(g_fc.onBytes(&rx[i], 1, g_tx, sizeof g_tx));
  }
}

constexpr std::uint32_t kBulkPollTicks = 25 * 250;  // 250 us at 25 MHz
}  // namespace

/// SysTick: only wakes the main loop to poll the bulk link.
extern "C" void SysTickHandler() {}

/// Control-period timer interrupt: the main loop runs the core's clock (the failsafe).
extern "C" void Timer1Handler() {
  airtube::board::PeriodTimer::clearInterrupt();
  g_tick_pending = 1;
}

/// UART0 RX interrupt: move the byte into the ring.
extern "C" void Uart0RxHandler() {
  airtube::board::Uart::clearRxInterrupt();
  while (airtube::board::Uart::readable()) {
    const std::uint8_t byte = airtube::board::Uart::read();
    if (g_rx_head - g_rx_tail < kRxSize) {
      g_rx[g_rx_head % kRxSize] = byte;
      g_rx_head = g_rx_head + 1;
    } else {
      g_rx_overflow = g_rx_overflow + 1;  // the link decoder will see a broken frame
    }
  }
}

extern "C" int airtubeMain() {
  airtube::board::Uart::init();
  airtube::board::Timer::init();
  airtube::board::PeriodTimer::init(airtube::board::Timer::kHz / 10);  // 100 ms
  airtube::board::Nvic::enable(airtube::board::kUart0RxIrq);
  airtube::board::Nvic::enable(airtube::board::kTimer1Irq);
  g_fc.init(airtube::app::Clock{&ticks, airtube::board::Timer::kHz}, &airtubeStackPeakBytes);
  {
    using Security = airtube::app::FlightComputer<AIRTUBE_FW_SCALAR>::Security;
    airtube::board::ProvisionedKey k = airtube::board::readKeySlot();
    g_fc.configureSecurity(k.signed_link ? Security::kSigned
                           : k.insecure  ? Security::kInsecure
                                         : Security::kNoKey,
                           k.signed_link ? k.key : nullptr);
    for (std::uint8_t& b : k.key) b = 0;  // the keyed hash states are all that is kept
  }
  g_use_bulk = airtube::board::bulkLinkRequested() && g_bulk.open();
  if (g_use_bulk) {
    for (;;) {
      // Sleep until the poll clock or the period timer; poll with the poll clock stopped.
      airtube::board::SysTick::start(kBulkPollTicks);
      __asm volatile("cpsid i" ::: "memory");
      if (g_tick_pending == 0) __asm volatile("wfi" ::: "memory");
      __asm volatile("cpsie i" ::: "memory");
      airtube::board::SysTick::stop();
      serviceBulkLink();
      if (g_tick_pending != 0) {
        g_tick_pending = 0;
        transmit(g_fc.onTick(g_tx, sizeof g_tx));
      }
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
      transmit(g_fc.onBytes(&byte, 1, g_tx, sizeof g_tx));
    }
    if (g_tick_pending != 0) {
      g_tick_pending = 0;
      transmit(g_fc.onTick(g_tx, sizeof g_tx));
    }
  }
}
