rteb_add_test(NAME rteb_planner_tests SOURCES global_path_test.cpp DEPS rteb::planner)
