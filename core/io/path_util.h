#pragma once
// Small path helpers shared by the readers (POSIX paths, no normalisation).
#include <sys/stat.h>

#include <string>

namespace evtrack {
namespace path {

inline bool IsRegularFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
inline bool IsDirectory(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
// "a/b/c.h5" -> "a/b"; "c.h5" -> ".".
inline std::string Dir(const std::string& p) {
  const size_t s = p.rfind('/');
  return s == std::string::npos ? "." : p.substr(0, s);
}
// "a/b/c.h5" -> "c.h5".
inline std::string Base(const std::string& p) {
  const size_t s = p.rfind('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}
inline bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace path
}  // namespace evtrack
