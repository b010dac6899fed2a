# A project outside the tree that uses only an installed airtube: find_package, the target, and
# nothing of the source tree. tests/package/package_test.sh builds it against a fresh install.
cmake_minimum_required(VERSION 3.25)
project(airtube_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(AIRTUBE_WANTED_VERSION 0.2 CACHE STRING "the version find_package asks for")
find_package(airtube ${AIRTUBE_WANTED_VERSION} CONFIG REQUIRED)
add_executable(mpc_one_step mpc_one_step.cpp)
target_link_libraries(mpc_one_step PRIVATE airtube::firmware)
set(AIRTUBE_CONSUMER_SCALAR double CACHE STRING "the controller's precision (float for a float-only build)")
target_compile_definitions(mpc_one_step PRIVATE AIRTUBE_CONSUMER_SCALAR=${AIRTUBE_CONSUMER_SCALAR})
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  # A bare-metal image (the Cortex-M toolchains; an aarch64 Linux build is an ordinary program): no printf (newlib's would allocate), newlib's start-up and system-call
  # stubs, and every allocation function wrapped to a symbol nobody defines, so that the link
  # fails if the library or the step asks for the heap.
  target_compile_definitions(mpc_one_step PRIVATE AIRTUBE_CONSUMER_BARE)
  # The heap check's own test: a step that allocates must not link.
  option(AIRTUBE_CONSUMER_PLANT_MALLOC "plant an allocation (the heap check must refuse it)" OFF)
  if(AIRTUBE_CONSUMER_PLANT_MALLOC)
    target_compile_definitions(mpc_one_step PRIVATE AIRTUBE_CONSUMER_PLANT_MALLOC)
  endif()
  target_compile_options(mpc_one_step PRIVATE -fno-exceptions -fno-rtti)
  target_link_options(mpc_one_step PRIVATE --specs=nosys.specs
    -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=_sbrk
    -Wl,--wrap=_malloc_r,--wrap=_calloc_r,--wrap=_realloc_r,--wrap=_free_r,--wrap=_sbrk_r)
endif()
