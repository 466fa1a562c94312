evtrack_module(NAME costs DEPS evtrack::representations Ceres::ceres)
# The per-point residual loop (the hot path of tracking) at -O3; bench_costs
# measured it within noise of -O2 (the inlined sampler is what made it faster).
# LinearizeAlignment's structure-of-arrays loops (the lean solver) vectorise
# with `omp simd` reductions (-fopenmp-simd: the pragma only, no OpenMP
# runtime) and AVX2 clones picked at run time; -ffp-contract=off so that the
# clones round alike; -fno-trapping-math for vector selects, -fno-math-errno
# for vector sqrt (errno is never read).
set_source_files_properties(alignment_cost.cc PROPERTIES COMPILE_OPTIONS
                            "-O3;-fopenmp-simd;-fno-trapping-math;-fno-math-errno;-ffp-contract=off")
