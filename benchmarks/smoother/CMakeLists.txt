rteb_add_benchmark(NAME rteb_smoother_benchmark SOURCES smoother_benchmark.cpp DEPS rteb::smoother)
target_include_directories(rteb_smoother_benchmark PRIVATE "${PROJECT_SOURCE_DIR}/tests/smoother")
