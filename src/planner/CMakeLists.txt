# rteb::planner: the rteb::Planner facade — the resilient cycle, local-goal selection, options
# from YAML.
rteb_add_component(NAME planner
  SOURCES planner.cpp options_io.cpp
  PUBLIC_DEPS rteb::hybrid_astar rteb::smoother rteb::teb rteb::goal_aligner rteb::voronoi
  PRIVATE_DEPS yaml-cpp)
