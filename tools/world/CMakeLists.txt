# The world (world_config.hpp): one struct, its command-line binding, and which flight kinds
# fly each item. Host only.
add_library(airtube_world STATIC src/world_config.cpp)
target_include_directories(airtube_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_world PUBLIC airtube_sim airtube_cli)
airtube_strict_warnings(airtube_world)
