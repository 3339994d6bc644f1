# rteb::smoother: the soft-constraint smoother (Ceres). (Still to come.)
rteb_add_component(NAME smoother PUBLIC_DEPS rteb::voronoi Ceres::ceres)
