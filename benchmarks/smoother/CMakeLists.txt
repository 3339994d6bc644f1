rteb_add_benchmark(NAME rteb_smoother_benchmark SOURCES smoother_benchmark.cpp
  DEPS rteb::smoother rteb::voronoi rteb::hybrid_astar)
# The narrow_gap world and the hybrid A* fixture are shared with the tests.
target_include_directories(rteb_smoother_benchmark PRIVATE "${PROJECT_SOURCE_DIR}/tests/smoother"
                                                           "${PROJECT_SOURCE_DIR}/tests/support")
