// The flight computer image on QEMU's mps2-an500 (Cortex-M7): the common flight loop
// (firmware/board/common/flight_loop.hpp) on CMSDK UART0, timed by CMSDK timer 0, its own clock
// ticked every control period by CMSDK timer 1.
#include "../common/flight_loop.hpp"
#include "board.hpp"

/// SysTick: only wakes the main loop to poll the bulk link.
extern "C" void SysTickHandler() {}

/// Control-period timer interrupt.
extern "C" void Timer1Handler() {
  airtube::board::PeriodTimer::clearInterrupt();
  airtube::board::periodElapsed();
}

/// UART0 RX interrupt: every byte waiting into the ring.
extern "C" void Uart0RxHandler() {
  airtube::board::Uart::clearRxInterrupt();
  while (airtube::board::Uart::readable()) airtube::board::rxByte(airtube::board::Uart::read());
}

extern "C" int airtubeMain() {
  airtube::board::runFlightComputer<airtube::board::Mps2Board>();
}
