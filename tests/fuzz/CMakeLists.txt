# libFuzzer harnesses, one per input parser (configure with -DEVTRACK_FUZZ=ON
# and clang; scripts/fuzz does both). Each fuzz_<name>.cc is one executable;
# corpus/<name>/ holds its committed seeds (regenerate with fuzz_make_seeds).
file(GLOB harnesses CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc)
set(all)
foreach(src ${harnesses})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE evtrack::io ${HDF5_C_LIBRARIES})
  target_include_directories(${name} PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND all ${name})
endforeach()
add_executable(fuzz_make_seeds make_seeds.cc)
target_link_libraries(fuzz_make_seeds PRIVATE evtrack::io ${HDF5_C_LIBRARIES})
target_include_directories(fuzz_make_seeds PRIVATE ${HDF5_C_INCLUDE_DIRS})
add_custom_target(fuzz_all DEPENDS ${all} fuzz_make_seeds)

# Every seed and every input that once crashed, hung or leaked (regressions/)
# runs through its harness as a ctest of this build (libFuzzer runs the given
# files once each and fails on a crash, a leak or a hang: > 5 s here, as a
# 0.15 s seed can take over 1 s under ASan on a loaded machine; the hangs
# found allocated tens to hundreds of MB, which the C++ tests of
# tests/core/fuzz_regression_test.cc check by peak RSS).
foreach(name ${all})
  string(REGEX REPLACE "^fuzz_" "" short ${name})
  file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${short}/*
       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${short}/*)
  if(inputs AND EVTRACK_BUILD_TESTS)
    # HDF5 harnesses unwind slowly so that leaks inside libhdf5 (no frame
    # pointers) match their suppressions (see scripts/fuzz).
    set(asan "detect_leaks=1:allocator_may_return_null=1")
    if(short MATCHES "^(h5_events|h5_depth|mvsec|tumvie|m3ed)$")
      set(asan "${asan}:fast_unwind_on_malloc=0")
    endif()
    add_test(NAME Fuzz.${short} COMMAND ${name} -timeout=5 -rss_limit_mb=2048 -malloc_limit_mb=1024 ${inputs})
    set_tests_properties(Fuzz.${short} PROPERTIES TIMEOUT 120 ENVIRONMENT
        "ASAN_OPTIONS=${asan};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
endforeach()
