evtrack_test(NAME core_tests DEPS evtrack::io evtrack::sim evtrack::core ${OpenCV_LIBS} ${HDF5_C_LIBRARIES})
target_include_directories(core_tests PRIVATE ${OpenCV_INCLUDE_DIRS} ${HDF5_C_INCLUDE_DIRS})
