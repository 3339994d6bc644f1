# rteb::teb: the timed-elastic-band optimiser (Ceres, kept private: the public headers are
# Ceres-free), the feasibility check and the command extraction.
rteb_add_component(NAME teb
  SOURCES timed_elastic_band.cpp teb_optimizer.cpp feasibility.cpp command.cpp
  PUBLIC_DEPS rteb::core
  PRIVATE_DEPS Ceres::ceres)
