# Small programs a user copies from. rteb_add_example(<name> <deps...>) builds examples/<name>.cpp.
function(rteb_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE RTEB_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()

rteb_add_example(load_map rteb::core)
rteb_add_example(voronoi_images rteb::voronoi)
rteb_add_example(hal_driver rteb::hal)
rteb_add_example(parallel_parking rteb::hybrid_astar rteb::smoother)
rteb_add_example(planner_parking rteb::rteb)
rteb_add_example(teb_band rteb::teb rteb::voronoi)
