# Command-line programs and the simulation library they share (not installed).
add_library(rteb_sim_lib STATIC sim/worlds.cpp sim/closed_loop.cpp sim/scenario.cpp sim/text.cpp)
target_include_directories(rteb_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_link_libraries(rteb_sim_lib PUBLIC rteb::planner rteb::hal)

# rteb_sim: one closed-loop run, with JSON and SVG output.
add_executable(rteb_sim rteb_sim.cpp)
target_link_libraries(rteb_sim PRIVATE rteb_sim_lib)

# rteb_map_info: what a map file holds, and whether the MRPB start/goal poses are free.
add_executable(rteb_map_info rteb_map_info.cpp)
target_link_libraries(rteb_map_info PRIVATE rteb_sim_lib)

# rteb_eval: the paper's experiments (tools/sim/evaluation.*), results as Markdown, CSV, JSON, SVG.
target_sources(rteb_sim_lib PRIVATE sim/evaluation.cpp)
target_compile_definitions(rteb_sim_lib PRIVATE RTEB_EVAL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
find_package(Threads REQUIRED)
target_link_libraries(rteb_sim_lib PUBLIC Threads::Threads)
add_executable(rteb_eval rteb_eval.cpp)
target_link_libraries(rteb_eval PRIVATE rteb_sim_lib)
