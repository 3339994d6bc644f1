# rteb::hybrid_astar: the recovery search (paper section "Hybrid A* with novel heuristic cost").
rteb_add_component(NAME hybrid_astar
  SOURCES reeds_shepp.cpp motion_primitives.cpp collision_checker.cpp obstacle_heuristic.cpp hybrid_astar.cpp
  PUBLIC_DEPS rteb::voronoi)
