// The netduinoplus2 (STM32F405) image's vector table (the start-up is
// firmware/board/common/startup.cpp): the initial stack pointer, the exception handlers, then
// the 82 external interrupts of the STM32F405 (TIM3, IRQ 29, and USART1, IRQ 37, are used).
#include "../common/core_vectors.hpp"

extern "C" {
void Usart1Handler();
void Tim3Handler();
}

__attribute__((section(".isr_vector"), used)) void (*const g_vectors[16 + 82])() = {
    AIRTUBE_CORE_VECTORS, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Tim3Handler,  // IRQ 29: TIM3, the control-period clock
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler,
    Usart1Handler,  // IRQ 37: USART1, the serial link
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,      Default_Handler, Default_Handler, Default_Handler,
};
