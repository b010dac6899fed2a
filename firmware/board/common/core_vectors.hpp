#pragma once
/// @file
/// The first 16 entries of every airtube image's vector table (ARMv7-M): the initial stack
/// pointer and the core's exceptions. A board's vectors.cpp puts AIRTUBE_CORE_VECTORS first in
/// its table, then its own external interrupts.
#include <cstdint>

extern "C" {
extern std::uint32_t _estack;  // from the board's linker script
void Reset_Handler();          // firmware/board/common/startup.cpp
void Default_Handler();
void SysTickHandler();  // the board's main.cpp: the bulk link's poll clock
}

// An initializer list cannot be shared as a constant (the stack pointer's address is not a
// constant expression), hence a macro.
// clang-format off
#define AIRTUBE_CORE_VECTORS                                                   \
  reinterpret_cast<void (*)()>(&_estack), /* initial stack pointer */          \
  Reset_Handler,                                                               \
  Default_Handler, /* NMI */                                                   \
  Default_Handler, /* HardFault */                                             \
  Default_Handler, /* MemManage */                                             \
  Default_Handler, /* BusFault */                                              \
  Default_Handler, /* UsageFault */                                            \
  nullptr, nullptr, nullptr, nullptr, /* reserved */                           \
  Default_Handler, /* SVCall */                                                \
  Default_Handler, /* DebugMonitor */                                          \
  nullptr,         /* reserved */                                              \
  Default_Handler, /* PendSV */                                                \
  SysTickHandler   /* SysTick */
// clang-format on
