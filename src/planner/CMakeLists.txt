# rteb::planner: the rteb::Planner facade. (Still to come.)
rteb_add_component(NAME planner PUBLIC_DEPS rteb::hybrid_astar rteb::smoother rteb::teb rteb::goal_aligner)
