# rteb::voronoi: distance map, Voronoi diagram and field. (Headers still to come.)
rteb_add_component(NAME voronoi PUBLIC_DEPS rteb::core)
