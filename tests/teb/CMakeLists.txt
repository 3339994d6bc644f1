rteb_add_test(NAME rteb_teb_tests
  SOURCES cost_terms_test.cpp optimizer_test.cpp band_test.cpp
  DEPS rteb::teb rteb::voronoi Ceres::ceres)
# The cost terms are private to the component (src/teb/cost_terms.hpp).
target_include_directories(rteb_teb_tests PRIVATE "${PROJECT_SOURCE_DIR}/src/teb")
