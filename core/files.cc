#include "core/files.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace evtrack {

bool IsDirectory(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

Status MakeDirs(const std::string& dir) {
  if (dir.empty()) return Status::Error("empty folder name");
  std::string cur;
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    cur = dir.substr(0, pos);
    if (cur.empty() || IsDirectory(cur)) continue;
    if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
      return Status::Error(cur + ": cannot create folder (" + std::strerror(errno) + ")");
  }
  if (!IsDirectory(dir)) return Status::Error(dir + ": cannot create folder (a file is in the way?)");
  if (access(dir.c_str(), W_OK) != 0) return Status::Error(dir + ": folder is not writable");
  return Status::Ok();
}

Status ReadTextFile(const std::string& path, std::string* text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status::Error(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  if (f.bad()) return Status::Error(path + ": read failed");
  *text = ss.str();
  return Status::Ok();
}

Status RenameFile(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    return Status::Error(to + ": cannot rename from " + from + ": " + std::strerror(errno));
  return Status::Ok();
}

Status WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::Error(tmp + ": cannot write file");
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return Status::Error(tmp + ": write failed (disk full?)");
    }
  }
  const Status s = RenameFile(tmp, path);
  if (!s.ok()) std::remove(tmp.c_str());
  return s;
}

bool IsMissingOrEmptyDir(const std::string& path) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return true;
  if (!S_ISDIR(st.st_mode)) return false;
  DIR* d = opendir(path.c_str());
  if (!d) return false;
  bool empty = true;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") empty = false;
  }
  closedir(d);
  return empty;
}

}  // namespace evtrack
