# solvers: the tracker, degeneracy analyser, policies, the odometry loop (vo/),
# the stereo mapper (mapping/) and windowed estimators (window/). It takes a
# Sequence through the header-only interface of core/io/sequence.h and links
# no reader. The sweep machinery (study/) is a target of its own.
evtrack_module(NAME solvers DIRS vo mapping window DEPS evtrack::costs PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(evtrack_solvers PRIVATE ${OpenCV_INCLUDE_DIRS})
# The mapper's per-event candidate loop vectorises at -O3 (bench_mapper).
set_source_files_properties(mapping/block_matching.cc PROPERTIES COMPILE_OPTIONS "-O3")
add_subdirectory(study)
