# evtrack_module(NAME <name> DEPS <targets...>)
# One library per module folder; sources are globbed so a new file needs no CMake edit.
set(EVTRACK_WARNINGS -Wall -Wextra)
function(evtrack_module)
  cmake_parse_arguments(M "" "NAME" "DEPS;PRIVATE_DEPS;DIRS" ${ARGN})
  set(globs)
  foreach(d ${M_DIRS})
    list(APPEND globs ${CMAKE_CURRENT_SOURCE_DIR}/${d}/*.cc)
  endforeach()
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${globs})
  list(FILTER srcs EXCLUDE REGEX "_test\\.cc$")
  add_library(evtrack_${M_NAME} ${srcs})
  add_library(evtrack::${M_NAME} ALIAS evtrack_${M_NAME})
  set_target_properties(evtrack_${M_NAME} PROPERTIES EXPORT_NAME ${M_NAME})
  target_include_directories(evtrack_${M_NAME} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/evtrack>)
  target_link_libraries(evtrack_${M_NAME} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_options(evtrack_${M_NAME} PRIVATE ${EVTRACK_WARNINGS})
  install(TARGETS evtrack_${M_NAME} EXPORT evtrackTargets
          ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
  file(GLOB hdrs RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  foreach(d ${M_DIRS})
    file(GLOB sub RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/*.h)
    list(APPEND hdrs ${sub})
  endforeach()
  foreach(h ${hdrs})
    get_filename_component(hd ${h} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION include/evtrack/${hd})
  endforeach()
endfunction()

# evtrack_test(NAME <name> DEPS <targets...>): one gtest binary from all *_test.cc in the folder.
function(evtrack_test)
  cmake_parse_arguments(T "" "NAME" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${T_NAME} ${srcs})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_options(${T_NAME} PRIVATE ${EVTRACK_WARNINGS})
  # EVTRACK_SOURCE_DIR / EVTRACK_BINARY_DIR come from tests/test_paths.h and the
  # one generated file behind it, so test compile lines hold no absolute path.
  evtrack_test_paths_library()
  target_link_libraries(${T_NAME} PRIVATE evtrack_test_paths)
  target_compile_options(${T_NAME} PRIVATE -include ${PROJECT_SOURCE_DIR}/tests/test_paths.h)
  # Each build tree has its own temp folder for ::testing::TempDir(), so that
  # two checkouts (or the Release and sanitizer builds) running their suites
  # at the same time never share a file of a test.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_tmp)
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
      ENVIRONMENT "TEST_TMPDIR=${CMAKE_BINARY_DIR}/test_tmp")
endfunction()

# evtrack_test_paths_library(): the static library of the generated test_paths.cc
# (this build tree's paths; tests/test_paths.h). Created once per build tree.
function(evtrack_test_paths_library)
  if(TARGET evtrack_test_paths)
    return()
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/test_paths.cc.in ${CMAKE_BINARY_DIR}/generated/test_paths.cc @ONLY)
  add_library(evtrack_test_paths STATIC ${CMAKE_BINARY_DIR}/generated/test_paths.cc)
  target_include_directories(evtrack_test_paths PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()
