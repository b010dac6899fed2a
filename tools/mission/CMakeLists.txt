# The mission (mission_config.hpp): one struct, its command-line binding and its flight-record
# binding. Host only.
add_library(airtube_mission STATIC src/mission_config.cpp)
target_include_directories(airtube_mission PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_mission PUBLIC airtube_route airtube_cli airtube_lcmtypes)
airtube_strict_warnings(airtube_mission)
