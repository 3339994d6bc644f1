# rteb::teb: the timed-elastic-band optimiser (Ceres). (Still to come.)
rteb_add_component(NAME teb PUBLIC_DEPS rteb::voronoi Ceres::ceres)
