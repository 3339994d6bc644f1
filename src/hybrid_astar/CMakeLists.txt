# rteb::hybrid_astar: the recovery search. (Headers still to come.)
rteb_add_component(NAME hybrid_astar PUBLIC_DEPS rteb::voronoi)
