# Command-line programs: rteb_map_info (until the simulator lands, the demo's main program).
add_executable(rteb_map_info rteb_map_info.cpp)
target_link_libraries(rteb_map_info PRIVATE rteb::core)
