// Where a test finds the checkout (configs, fixtures) and its build tree.
//
// Force-included into every test translation unit (cmake/EvtrackHelpers.cmake,
// evtrack_test()). The paths themselves live in ONE generated file per build
// tree (test_paths.cc, from cmake/test_paths.cc.in), not in each test's
// compile line, so that two checkouts in different folders compile identical
// command lines and share ccache entries: a fresh clone recompiles one file
// instead of every test.
#pragma once

namespace evtrack::test_paths {
const char* SourceDir();      // absolute path of the checkout, no trailing '/'
const char* BinaryDir();      // absolute path of the build tree, no trailing '/'
const char* EvtrackBinary();  // the evtrack program under test (apps_tests only)
}  // namespace evtrack::test_paths

#define EVTRACK_SOURCE_DIR (::evtrack::test_paths::SourceDir())
#define EVTRACK_BINARY_DIR (::evtrack::test_paths::BinaryDir())
