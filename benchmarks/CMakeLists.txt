# One folder per component; a folder is picked up as soon as it has a CMakeLists.txt.
# Binaries land in ${build}/benchmarks; scripts/bench.sh runs them all.
foreach(component core voronoi hybrid_astar smoother teb goal_aligner hal planner)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()
