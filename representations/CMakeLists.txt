evtrack_module(NAME representations DEPS evtrack::core Ceres::ceres PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(evtrack_representations PRIVATE ${OpenCV_INCLUDE_DIRS})
