evtrack_module(NAME costs DEPS evtrack::representations Ceres::ceres)
