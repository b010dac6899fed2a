# The portable flight-software library: no heap, no exceptions, no RTTI, no OS.
#
# Its templates are compiled once per precision (one file a class and a precision, so that a
# two-core build does them side by side). The host, aarch64 and the Cortex-M7 (whose two images
# fly double and float) build both; the Cortex-M4F flies the float controller only, so its
# build leaves out the double instances: about 25 s of compiler time that no image linked.
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "cortex-m4")
  set(AIRTUBE_FIRMWARE_PRECISIONS float)
else()
  set(AIRTUBE_FIRMWARE_PRECISIONS double float)
endif()
set(AIRTUBE_FIRMWARE_PER_PRECISION "")
foreach(precision ${AIRTUBE_FIRMWARE_PRECISIONS})
  list(APPEND AIRTUBE_FIRMWARE_PER_PRECISION
       src/solver/flight_solver_${precision}.cpp
       src/app/flight_core_${precision}.cpp
       src/app/flight_computer_${precision}.cpp
       src/control/mpc_controller_${precision}.cpp
       src/control/progress_mpc_${precision}.cpp)
endforeach()
add_library(airtube_firmware STATIC
  ${AIRTUBE_FIRMWARE_PER_PRECISION}
  src/model/linear_model.cpp
  src/route/route_plan.cpp
  src/route/path_frame.cpp
  src/route/progress_path.cpp
  src/esc/dshot.cpp
  src/esc/esc_commander.cpp
  src/crypto/sha256.cpp
  src/link/signature.cpp
  src/link/frame_authenticator.cpp
  src/link/serial_frame.cpp
  src/link/link_messages.cpp
  src/link/route_transfer.cpp
  src/app/state_intake.cpp
  src/app/nav_filter.cpp
  src/app/dead_reckoning.cpp
  src/app/motor_monitor.cpp
  src/app/flight_core_names.cpp
  src/control/descent_controller.cpp
  src/control/mpc_controller_checks.cpp
  src/control/progress_economics.cpp
)
# Under clang (the sanitizer build) the precompiled Eigen core pays here too: from scratch, four
# builds each way back to back, 92 -> 82 CPU-s for the library (the VM's spread is +-6). GCC
# builds its heavy files slower from the header (see airtube_precompiled_headers). Adding the
# controller's headers to it gained nothing more.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  airtube_precompiled_headers(airtube_firmware)
endif()
target_include_directories(airtube_firmware PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The version header (airtube/firmware/version.hpp), generated from the VERSION file.
set(AIRTUBE_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${AIRTUBE_GENERATED_INCLUDE}/airtube/firmware/version.hpp @ONLY)
target_include_directories(airtube_firmware PUBLIC $<BUILD_INTERFACE:${AIRTUBE_GENERATED_INCLUDE}>)
target_link_libraries(airtube_firmware PUBLIC Eigen3::Eigen)
airtube_strict_warnings(airtube_firmware)
airtube_firmware_rules(airtube_firmware)

# --- the flight computer images (cortex-m7 and cortex-m4f presets) -------------------------------
# Any allocation fails the link: malloc & co. are wrapped to symbols that nobody defines.
set(AIRTUBE_NO_HEAP_LINK
    -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=_sbrk
    -Wl,--wrap=_malloc_r,--wrap=_calloc_r,--wrap=_realloc_r,--wrap=_free_r,--wrap=_sbrk_r)
# airtube_image(NAME SCALAR BOARD LINKER_SCRIPT): one image of the common flight loop.
function(airtube_image image scalar board script)
  add_executable(${image} board/common/startup.cpp board/${board}/vectors.cpp
                          board/${board}/main.cpp)
  set_target_properties(${image} PROPERTIES SUFFIX ".elf")
  target_compile_definitions(${image} PRIVATE AIRTUBE_FW_SCALAR=${scalar})
  target_link_libraries(${image} PRIVATE airtube_firmware)
  airtube_strict_warnings(${image})
  airtube_firmware_rules(${image})
  target_link_options(${image} PRIVATE -T${PROJECT_SOURCE_DIR}/toolchain/${script} -nostartfiles
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${image}.map ${AIRTUBE_NO_HEAP_LINK})
  # The size report of every build (text, data, bss).
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND arm-none-eabi-size $<TARGET_FILE:${image}>
    COMMENT "size of ${image}")
endfunction()
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "cortex-m7")
  # mps2-an500 (Cortex-M7, double-precision FPU): both precisions.
  foreach(variant double float)
    airtube_image(airtube-fw-${variant} ${variant} mps2_an500 mps2-an500.ld)
  endforeach()
elseif(CMAKE_SYSTEM_PROCESSOR STREQUAL "cortex-m4")
  # netduinoplus2 (STM32F405, Cortex-M4F, single-precision FPU): the float controller only. Its
  # 128 KiB of SRAM hold a plan of 160 primitives, not 256, and the tracking solver's workspace
  # is in the core-coupled RAM (docs/pil.md "A second flight computer").
  target_compile_definitions(airtube_firmware PUBLIC AIRTUBE_MAX_PLAN_PRIMITIVES=160
                                                     AIRTUBE_BOARD_PLACES_SOLVER)
  airtube_image(airtube-fw-m4f-float float netduinoplus2 netduinoplus2.ld)
endif()

# --- the installed package: the library, its headers, a CMake config and a pkg-config file -----
# `cmake --install BUILD --prefix P` (or `--component firmware` for this part alone). The
# definitions every user must compile with (the Eigen alignment; on the Cortex-M4F the plan's
# capacity and the board's solver placement) travel with the target and in the .pc file.
set_target_properties(airtube_firmware PROPERTIES EXPORT_NAME firmware)
target_include_directories(airtube_firmware PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS airtube_firmware EXPORT airtubeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT firmware)
install(DIRECTORY include/airtube DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT firmware
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${AIRTUBE_GENERATED_INCLUDE}/airtube/firmware/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/airtube/firmware COMPONENT firmware)
set(AIRTUBE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/airtube)
install(EXPORT airtubeTargets NAMESPACE airtube:: DESTINATION ${AIRTUBE_CMAKE_DIR}
        COMPONENT firmware)
configure_package_config_file(cmake/airtubeConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/airtubeConfig.cmake
                              INSTALL_DESTINATION ${AIRTUBE_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/airtubeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airtubeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/airtubeConfigVersion.cmake
        DESTINATION ${AIRTUBE_CMAKE_DIR} COMPONENT firmware)
get_target_property(airtube_public_definitions airtube_firmware INTERFACE_COMPILE_DEFINITIONS)
list(TRANSFORM airtube_public_definitions PREPEND "-D")
list(JOIN airtube_public_definitions " " AIRTUBE_PC_DEFINITIONS)
# Relocatable: the prefix is found from the .pc file's own folder, wherever it was installed.
file(RELATIVE_PATH AIRTUBE_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/airtube-firmware.pc.in ${CMAKE_CURRENT_BINARY_DIR}/airtube-firmware.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airtube-firmware.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT firmware)
