evtrack_module(NAME costs DEPS evtrack::representations Ceres::ceres)
# The per-point residual loop inlines Ceres' bicubic interpolator only at -O3
# (bench_costs: about 25% less time per frame than at -O2).
set_source_files_properties(alignment_cost.cc PROPERTIES COMPILE_OPTIONS "-O3")
