include(GoogleTest)
add_subdirectory(core)
add_subdirectory(representations)
add_subdirectory(costs)
add_subdirectory(solvers)
add_subdirectory(apps)
if(EVTRACK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# `cmake --install` + find_package(evtrack) from a separate project.
add_test(NAME Install.FindPackageConsumer
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Install.FindPackageConsumer PROPERTIES TIMEOUT 300)
# ARCHITECTURE.md's layering: includes point down only, the costs tests link no
# reader library, no type name is defined twice.
add_test(NAME Layering.IncludesLinksTypeNames
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
# scripts/window_error_decomposition.py (README, "Sliding-window estimation") on a run with a known answer.
add_test(NAME Scripts.WindowErrorDecomposition
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/window_error_decomposition_test.py
                 ${PROJECT_SOURCE_DIR}/scripts)
