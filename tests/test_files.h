// Temporary folders and whole-file reads, for tests that write files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace evtrack::test_files {

// A fresh, empty folder <system temp>/evtrack_<tag>_<pid> (removed first if
// it exists): one per tag and process, so parallel ctest runs do not meet.
inline std::string FreshTempDir(const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / ("evtrack_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// The whole file as bytes ("" if it cannot be read).
inline std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace evtrack::test_files
