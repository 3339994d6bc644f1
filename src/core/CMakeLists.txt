# rteb::core: geometry, vehicle model, footprint, occupancy grid (header-only), and map file
# I/O (compiled, because it parses YAML with yaml-cpp).
rteb_add_component(NAME core
  SOURCES file_io.cpp map_io.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
