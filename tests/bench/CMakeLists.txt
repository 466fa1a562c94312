# One benchmark binary per *_bench.cc, all built by default: bin/bench_<name>.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${name})
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE evtrack::study evtrack::solvers evtrack::costs
                        evtrack::representations evtrack::io evtrack::sim evtrack::core benchmark::benchmark)
  target_compile_options(bench_${name} PRIVATE ${EVTRACK_WARNINGS})
endforeach()
