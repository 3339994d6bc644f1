rteb_add_benchmark(NAME rteb_voronoi_benchmark SOURCES voronoi_benchmark.cpp DEPS rteb::voronoi)
