// The flight computer image on QEMU's netduinoplus2 (STM32F405, Cortex-M4F, single-precision
// FPU): the common flight loop (firmware/board/common/flight_loop.hpp) with the float
// controller on USART1, timed by TIM2, its own clock ticked every control period by TIM3.
#include "../common/flight_loop.hpp"
#include "board.hpp"

/// SysTick: only wakes the main loop to poll the bulk link.
extern "C" void SysTickHandler() {}

/// Control-period timer interrupt (TIM3 update).
extern "C" void Tim3Handler() {
  airtube::board::PeriodTimer::clearUpdate();
  airtube::board::periodElapsed();
}

/// USART1 interrupt: every byte waiting into the ring (reading DR clears RXNE).
extern "C" void Usart1Handler() {
  while (airtube::board::Usart::readable()) airtube::board::rxByte(airtube::board::Usart::read());
}

extern "C" int airtubeMain() {
  airtube::board::runFlightComputer<airtube::board::Netduinoplus2Board>();
}
