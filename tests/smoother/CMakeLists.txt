rteb_add_test(NAME rteb_smoother_tests
  SOURCES smoother_costs_test.cpp smoother_test.cpp smoother_distance_map_test.cpp
  DEPS rteb::smoother rteb::voronoi Ceres::ceres)
# The cost-term tests include the component's private header smoother_costs.hpp.
target_include_directories(rteb_smoother_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/smoother")
