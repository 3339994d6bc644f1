# rteb::voronoi: distance map (exact EDT + incremental updates), Voronoi diagram, d_vor and the
# Voronoi field, with interpolated queries.
rteb_add_component(NAME voronoi
  SOURCES distance_map.cpp row_kernels.cpp site_distance_transform.cpp
  PUBLIC_DEPS rteb::core)
# The field's float arithmetic must not be contracted into FMAs, so that the vectorised and the
# scalar (incremental) paths give the same values bit for bit.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(row_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
