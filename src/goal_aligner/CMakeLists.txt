# rteb::goal_aligner: intermediate-pose goal alignment (header-only).
rteb_add_component(NAME goal_aligner PUBLIC_DEPS rteb::core)
