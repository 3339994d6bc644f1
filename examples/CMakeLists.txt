# Small programs a user copies from. rteb_add_example(<name> <deps...>) builds examples/<name>.cpp
# and, with the tests, runs it as one (in a folder of its own: the examples write their outputs
# there).
function(rteb_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE RTEB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  if(RTEB_BUILD_TESTS)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/run_${name})
    file(MAKE_DIRECTORY ${dir})
    add_test(NAME example.${name} COMMAND ${name} WORKING_DIRECTORY ${dir})
    set_tests_properties(example.${name} PROPERTIES LABELS example)
  endif()
endfunction()

rteb_add_example(load_map rteb::core)
rteb_add_example(voronoi_images rteb::voronoi)
rteb_add_example(hal_driver rteb::hal)
rteb_add_example(goal_aligner rteb::goal_aligner)
rteb_add_example(parallel_parking rteb::hybrid_astar rteb::smoother)
rteb_add_example(planner_parking rteb::rteb)
rteb_add_example(teb_band rteb::teb rteb::voronoi)
