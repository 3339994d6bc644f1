rteb_add_benchmark(NAME rteb_hal_benchmark SOURCES hal_benchmark.cpp DEPS rteb::hal)
