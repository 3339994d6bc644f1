rteb_add_test(NAME rteb_goal_aligner_tests SOURCES goal_aligner_test.cpp DEPS rteb::goal_aligner)
