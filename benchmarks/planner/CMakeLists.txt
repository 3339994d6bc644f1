rteb_add_benchmark(NAME rteb_planner_benchmark SOURCES planner_benchmark.cpp DEPS rteb::planner)
