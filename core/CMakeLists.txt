# core: the base library (events, time, geometry, cameras, trajectories, maps,
# config, evaluation, shared utilities). The readers/writers (core/io) and the
# simulator (core/sim) are targets of their own, so that linking the costs or
# the tracker pulls in no HDF5, bag, lz4 or bz2 code.
evtrack_module(NAME core DIRS eval
  DEPS Eigen3::Eigen glog::glog yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(evtrack_core PRIVATE ${OpenCV_INCLUDE_DIRS})
add_subdirectory(sim)
add_subdirectory(io)
# ProjectRectifiedBatch (the lean linearisation's and the point selection's
# projection pass) vectorises at -O3, in AVX2 / AVX-512 clones that round as
# the baseline does (-ffp-contract=off; -fno-trapping-math for the selects).
set_source_files_properties(projection.cc PROPERTIES COMPILE_OPTIONS "-O3;-fno-trapping-math;-ffp-contract=off")
