rteb_add_benchmark(NAME rteb_teb_benchmark SOURCES teb_benchmark.cpp DEPS rteb::teb rteb::voronoi)
# The scenario fixtures are shared with the tests.
target_include_directories(rteb_teb_benchmark PRIVATE "${PROJECT_SOURCE_DIR}/tests/teb")
