rteb_add_test(NAME rteb_smoother_tests
  SOURCES smoother_costs_test.cpp smoother_test.cpp smoother_distance_map_test.cpp smoother_scenario_test.cpp
  DEPS rteb::smoother rteb::voronoi rteb::hybrid_astar Ceres::ceres)
# The cost-term tests include the component's private header smoother_costs.hpp; the scenario
# tests the shared scenario worlds.
target_include_directories(rteb_smoother_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/smoother"
                                                       "${PROJECT_SOURCE_DIR}/tests/support")
