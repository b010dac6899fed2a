# Strict warnings for project code only. Third-party headers (Eigen, Catch2, LCM) come in as
# SYSTEM includes so that they are not held to these rules.
function(airtube_strict_warnings target)
  # -Wno-use-after-free: GCC 12 reports a false positive inside Eigen's aligned realloc.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow
                                           -Wnon-virtual-dtor
                                           $<$<CXX_COMPILER_ID:GNU>:-Wno-use-after-free>)
endfunction()

# Rules of the flight-computer code: no exceptions, no RTTI, Eigen may not allocate,
# and a stack usage file (.su) next to every object. No implicit conversion that may change a
# value or its sign (-Wconversion -Wsign-conversion, with -Werror above): GCC's, the compiler of
# every flight build (host, aarch64, both ARM boards). Clang's -Wconversion is another set (it
# adds int-to-float precision warnings) and is not what the flight builds are held to; the
# sanitizer build, the one clang build, leaves it out (docs/coding-standard.md).
function(airtube_firmware_rules target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fstack-usage
                                           -Wdouble-promotion
                                           $<$<CXX_COMPILER_ID:GNU>:-Wconversion -Wsign-conversion>)
  # EIGEN_NO_MALLOC is private: test code that links the firmware may use dynamic matrices
  # for its references. The alignment must agree everywhere (it changes the ABI): public.
  target_compile_definitions(${target} PRIVATE EIGEN_NO_MALLOC PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
endfunction()
