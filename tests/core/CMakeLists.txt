rteb_add_test(NAME rteb_core_tests
  SOURCES pose2_test.cpp ackermann_model_test.cpp footprint_test.cpp occupancy_grid_test.cpp
          collision_test.cpp file_io_test.cpp map_io_test.cpp trajectory_test.cpp result_test.cpp
  DEPS rteb::core)
