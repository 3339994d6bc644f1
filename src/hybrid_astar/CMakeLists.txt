# rteb::hybrid_astar: the recovery search (paper section "Hybrid A* with novel heuristic cost").
rteb_add_component(NAME hybrid_astar
  SOURCES reeds_shepp.cpp
  PUBLIC_DEPS rteb::voronoi)
