evtrack_module(NAME solvers DIRS study mapping DEPS evtrack::costs PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(evtrack_solvers PRIVATE ${OpenCV_INCLUDE_DIRS})
# The mapper's per-event candidate loop vectorises at -O3 (bench_mapper).
set_source_files_properties(mapping/block_matching.cc PROPERTIES COMPILE_OPTIONS "-O3")
