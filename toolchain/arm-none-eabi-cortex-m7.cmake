# Cortex-M7 with double-precision FPU (STM32H7 class), bare metal, newlib-nano.
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
set(AIRTUBE_ARM_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
