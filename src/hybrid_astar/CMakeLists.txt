# rteb::hybrid_astar: the recovery search (paper section "Hybrid A* with novel heuristic cost").
rteb_add_component(NAME hybrid_astar
  SOURCES reeds_shepp.cpp motion_primitives.cpp collision_checker.cpp obstacle_heuristic.cpp search_kernels.cpp
    hybrid_astar.cpp
  PUBLIC_DEPS rteb::voronoi)
# The search kernel's loop vectorises only when the compiler may evaluate both sides of a select
# (no trapping floating-point exceptions, which nothing here relies on); no FMA contraction, so
# that its AVX2 and portable builds give the same doubles; and no -ffast-math, whose
# reassociation would undo its exact floor (first: -fno-fast-math turns trapping math back on).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(search_kernels.cpp PROPERTIES COMPILE_OPTIONS
    "-fno-fast-math;-ffp-contract=off;-fno-trapping-math")
endif()
