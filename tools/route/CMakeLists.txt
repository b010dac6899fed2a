# Route files (TOML) and their projection to local metres (GeographicLib). Host only.
add_library(airtube_route STATIC src/route_file.cpp src/local_route.cpp src/flight_plan.cpp)
target_include_directories(airtube_route PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(airtube_route SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
# toml++ from its headers only (route_file.cpp says why): its include path, not its library.
target_include_directories(airtube_route SYSTEM PRIVATE
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
# airtube_cli: the *_cli.hpp headers declare the route, tube and controller options on it.
target_link_libraries(airtube_route PUBLIC airtube_firmware airtube_cli
                                    PRIVATE ${GeographicLib_LIBRARIES})
airtube_strict_warnings(airtube_route)
