rteb_add_benchmark(NAME rteb_core_benchmark SOURCES grid_benchmark.cpp DEPS rteb::core)
