rteb_add_test(NAME rteb_voronoi_tests
  SOURCES distance_map_test.cpp field_test.cpp voronoi_test.cpp incremental_test.cpp incremental_border_test.cpp mrpb_test.cpp kernels_test.cpp
  DEPS rteb::voronoi)
