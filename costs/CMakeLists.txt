evtrack_module(NAME costs DEPS evtrack::representations Ceres::ceres)
# The per-point residual loop (the hot path of tracking) at -O3; bench_costs
# measured it within noise of -O2 (the inlined sampler is what made it faster).
set_source_files_properties(alignment_cost.cc PROPERTIES COMPILE_OPTIONS "-O3")
