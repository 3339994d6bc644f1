rteb_add_benchmark(NAME rteb_hybrid_astar_benchmark SOURCES hybrid_astar_benchmark.cpp DEPS rteb::hybrid_astar)
# The scenario worlds are shared with the tests.
target_include_directories(rteb_hybrid_astar_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
