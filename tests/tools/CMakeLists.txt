find_package(tinyxml2 CONFIG REQUIRED)  # test-only: a real XML parser checks the SVG output
rteb_add_test(NAME rteb_sim_tests SOURCES worlds_test.cpp sensor_test.cpp svg_test.cpp evaluation_test.cpp closed_loop_test.cpp text_test.cpp
  DEPS rteb_sim_lib tinyxml2::tinyxml2)
