# Strict warnings for project code only. Third-party headers (Eigen, Catch2, LCM) come in as
# SYSTEM includes so that they are not held to these rules.
function(airtube_strict_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor)
endfunction()

# Rules of the flight-computer code: no exceptions, no RTTI, Eigen may not allocate,
# and a stack usage file (.su) next to every object.
function(airtube_firmware_rules target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fstack-usage
                                           -Wdouble-promotion)
  target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC EIGEN_MAX_ALIGN_BYTES=16)
endfunction()
