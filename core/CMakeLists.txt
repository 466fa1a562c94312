evtrack_module(NAME core DIRS io sim eval
  DEPS Eigen3::Eigen glog::glog yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${OpenCV_LIBS} ${HDF5_C_LIBRARIES} ${LZ4_LIBRARY} BZip2::BZip2 ${LZF_LIBRARY} ${ZSTD_LIBRARY})
target_include_directories(evtrack_core PRIVATE ${OpenCV_INCLUDE_DIRS} ${HDF5_C_INCLUDE_DIRS} ${LZ4_INCLUDE_DIR} ${LZF_INCLUDE_DIR}
                           ${ZSTD_INCLUDE_DIR})
