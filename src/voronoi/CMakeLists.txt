# rteb::voronoi: distance map (exact EDT + incremental updates), Voronoi diagram, d_vor and the
# Voronoi field, with interpolated queries.
rteb_add_component(NAME voronoi
  SOURCES distance_map.cpp site_distance_transform.cpp
  PUBLIC_DEPS rteb::core)
