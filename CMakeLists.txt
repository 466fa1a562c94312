cmake_minimum_required(VERSION 3.16)
project(evtrack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's default -O3: nearly the same speed, much faster builds.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(EVTRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EVTRACK_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(EVTRACK_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(EVTRACK_LTO_ODR "Link-time optimisation with -Wodr -Werror=odr: catches two different definitions of one type" OFF)
option(EVTRACK_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan; see scripts/fuzz)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(EVTRACK_SANITIZE OR EVTRACK_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EVTRACK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(EVTRACK_LTO_ODR)
  add_compile_options(-flto=auto -Wodr -Werror=odr)
  add_link_options(-flto=auto -Wodr -Werror=odr)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EvtrackDependencies)   # find_package for everything, gflags/glog seams
include(EvtrackHelpers)        # evtrack_module(), evtrack_test()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_subdirectory(core)
add_subdirectory(representations)
add_subdirectory(costs)
add_subdirectory(solvers)
add_subdirectory(apps)
if(EVTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EVTRACK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(EvtrackInstall)
