# What the bare-metal ARM toolchains share (included by arm-none-eabi-cortex-*.cmake, which set
# CMAKE_SYSTEM_PROCESSOR and AIRTUBE_ARM_FLAGS first): arm-none-eabi-gcc, newlib-nano, sections
# collected by the linker.
set(CMAKE_SYSTEM_NAME Generic)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# Without an OS there is nothing to link a test executable against: try_compile builds a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_FLAGS_INIT "${AIRTUBE_ARM_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${AIRTUBE_ARM_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${AIRTUBE_ARM_FLAGS} --specs=nano.specs -Wl,--gc-sections")

# Eigen's headers are portable; use the host copy without searching the host for libraries.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
