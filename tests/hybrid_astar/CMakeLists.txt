rteb_add_test(NAME rteb_hybrid_astar_tests
  SOURCES reeds_shepp_test.cpp
  DEPS rteb::hybrid_astar)
