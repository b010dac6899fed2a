# Cortex-M4F with single-precision FPU (STM32F4 class: the Crazyflie's), bare metal, newlib-nano.
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(AIRTUBE_ARM_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
