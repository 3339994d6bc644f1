# Command-line programs and the simulation library they share (not installed).
add_library(rteb_sim_lib STATIC sim/worlds.cpp sim/closed_loop.cpp sim/scenario.cpp)
target_include_directories(rteb_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(rteb_sim_lib PUBLIC rteb::planner rteb::hal)

# rteb_sim: one closed-loop run, with JSON and SVG output.
add_executable(rteb_sim rteb_sim.cpp)
target_link_libraries(rteb_sim PRIVATE rteb_sim_lib)

# rteb_map_info: what a map file holds, and whether the MRPB start/goal poses are free.
add_executable(rteb_map_info rteb_map_info.cpp)
target_link_libraries(rteb_map_info PRIVATE rteb::core)
