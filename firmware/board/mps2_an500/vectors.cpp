// The mps2-an500 image's vector table (the start-up is firmware/board/common/startup.cpp): the
// initial stack pointer, the exception handlers, then the external interrupts of mps2-an500
// (UART0 RX, IRQ 0, and timer 1, IRQ 9, are used).
#include "../common/core_vectors.hpp"

extern "C" {
void Uart0RxHandler();
void Timer1Handler();
}

__attribute__((section(".isr_vector"), used)) void (*const g_vectors[16 + 32])() = {
    AIRTUBE_CORE_VECTORS,
    Uart0RxHandler,  // IRQ 0: UART0 RX
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,  // 1-5
    Default_Handler,      Default_Handler,
    Default_Handler,  // 6-8
    Timer1Handler,    // IRQ 9: CMSDK timer 1, the control-period clock
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler,
};
