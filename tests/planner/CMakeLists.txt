rteb_add_test(NAME rteb_planner_tests SOURCES global_path_test.cpp planner_test.cpp DEPS rteb::planner rteb_sim_lib)
# FillRect from the shared scenario worlds in tests/support/.
target_include_directories(rteb_planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
