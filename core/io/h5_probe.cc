#include "core/io/h5_probe.h"

#include <fcntl.h>
#include <hdf5.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <tuple>

namespace evtrack {
namespace h5 {
namespace {

constexpr int kTimeoutMs = 60000;  // metadata only: far above any real file's open

// ---- The prober (the forked process) ----------------------------------------
//
// Requests: a 4-byte length and the path. Replies, one line each: "O" + the
// object's path before it is opened, then a newline once it is open (and, for
// a dataset, queried); "E" when the whole file was opened; "F" if H5Fopen
// failed. A prober killed while opening an object leaves "O<path>" unfinished.

bool SendAll(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, data, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

bool RecvAll(int fd, char* data, size_t n) {
  while (n > 0) {
    const ssize_t r = ::recv(fd, data, n, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    data += r;
    n -= static_cast<size_t>(r);
  }
  return true;
}

void Reply(int fd, const std::string& s) {
  if (!SendAll(fd, s.data(), s.size())) ::_exit(0);  // the parent is gone
}

struct Walk {
  int fd;
  int depth;
  std::string prefix;
  std::set<haddr_t>* seen;
};

void Visit(hid_t group, Walk* w);

// The dataset's type, dataspace and creation properties, as the readers
// query them.
void QueryDataset(hid_t d) {
  const hid_t type = H5Dget_type(d), space = H5Dget_space(d), dcpl = H5Dget_create_plist(d);
  hsize_t dims[H5S_MAX_RANK];
  if (type >= 0) {
    H5Tget_size(type);
    H5Tget_class(type);
    H5Tclose(type);
  }
  if (space >= 0) {
    H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
  }
  if (dcpl >= 0) {
    if (H5Pget_layout(dcpl) == H5D_CHUNKED) H5Pget_chunk(dcpl, H5S_MAX_RANK, dims);
    H5Pget_nfilters(dcpl);
    H5Pclose(dcpl);
  }
}

// Links are followed group by group (H5Literate, which goes on past an object
// it cannot open, where H5Ovisit stops).
herr_t VisitLink(hid_t group, const char* name, const H5L_info_t* link, void* data) {
  Walk* w = static_cast<Walk*>(data);
  if (link->type != H5L_TYPE_HARD) return 0;  // soft / external links: not followed
  const std::string path = w->prefix + name;
  Reply(w->fd, "O" + path + "\n");
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);  // a dataset: H5Dopen2 inside
  H5O_info_t info;
  const bool first =
      obj >= 0 && H5Oget_info2(obj, &info, H5O_INFO_BASIC) >= 0 && w->seen->insert(info.addr).second;
  if (first && info.type == H5O_TYPE_DATASET) QueryDataset(obj);
  Reply(w->fd, "D\n");
  if (first && info.type == H5O_TYPE_GROUP && w->depth < 32) {
    Walk inner{w->fd, w->depth + 1, path + "/", w->seen};
    Visit(obj, &inner);
  }
  if (obj >= 0) H5Oclose(obj);
  return 0;
}

void Visit(hid_t group, Walk* w) {
  hsize_t idx = 0;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_NATIVE, &idx, VisitLink, w);
}

// One request, in a worker forked by the prober per file: whatever libhdf5
// does to it, only the worker dies.
[[noreturn]] void WorkerMain(int fd, const std::string& path) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    Reply(fd, "F\n");
    ::_exit(0);
  }
  std::set<haddr_t> seen;
  Walk root{fd, 0, "", &seen};
  Visit(f, &root);
  Reply(fd, "E\n");
  ::_exit(0);  // the file is not closed: nothing else runs in this process
}

// Every descriptor but 0-2 and `keep` closed: the prober must not hold the
// parent's files (an HDF5 writer's flock would outlive the parent's close).
void CloseInheritedFiles(int keep) {
  const long max = ::sysconf(_SC_OPEN_MAX);
  const int top = max > 0 && max < 65536 ? static_cast<int>(max) : 65536;
  if (::syscall(SYS_close_range, 3u, static_cast<unsigned>(keep - 1), 0u) != 0 ||
      ::syscall(SYS_close_range, static_cast<unsigned>(keep + 1), ~0u, 0u) != 0) {
    for (int fd = 3; fd < top; ++fd)
      if (fd != keep) ::close(fd);
  }
}

[[noreturn]] void ProberMain(int fd, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(0);
  struct sigaction dfl = {};
  dfl.sa_handler = SIG_DFL;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP}) ::sigaction(sig, &dfl, nullptr);
  CloseInheritedFiles(fd);
  // A clean library: whatever the parent had open is forgotten (its file
  // descriptors are closed above, so nothing of theirs can be written).
  H5close();
  H5open();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const int null_fd = ::open("/dev/null", O_RDWR);
  if (null_fd >= 0) {
    ::dup2(null_fd, 0);
    ::dup2(null_fd, 1);  // a pipe on stdout must not wait for the prober
    if (null_fd > 2 && null_fd != fd) ::close(null_fd);
  }
  for (;;) {
    uint32_t n = 0;
    if (!RecvAll(fd, reinterpret_cast<char*>(&n), sizeof(n)) || n > (1u << 20)) ::_exit(0);
    std::string path(n, '\0');
    if (!RecvAll(fd, &path[0], n)) ::_exit(0);
    const pid_t worker = ::fork();
    if (worker == 0) WorkerMain(fd, path);
    int status = 0;
    if (worker > 0) {
      while (::waitpid(worker, &status, 0) < 0 && errno == EINTR) {
      }
    }
    // The last line of every reply: how the worker ended ("Z0": finished,
    // "Z<signal>": killed, "Z<1000 + status>": exited with a non-zero status,
    // as a sanitizer or libFuzzer's malloc limit makes it; "Z-1": not started).
    int code = 0;
    if (worker < 0) {
      code = -1;
    } else if (WIFSIGNALED(status)) {
      code = WTERMSIG(status);
    } else if (WEXITSTATUS(status) != 0) {
      code = 1000 + WEXITSTATUS(status);
    }
    Reply(fd, "Z" + std::to_string(code) + "\n");
  }
}

// ---- The parent's side --------------------------------------------------------

std::mutex g_mutex;  // guards everything below
pid_t g_pid = -1;
int g_fd = -1;
uint64_t g_started = 0;
// Device, inode, size, modification time of the files that passed.
using FileKey = std::tuple<uint64_t, uint64_t, int64_t, int64_t, int64_t>;
std::set<FileKey>* g_passed = new std::set<FileKey>();  // never destroyed: used until exit

void StopProber() {
  if (g_fd >= 0) ::close(g_fd);
  g_fd = -1;
  // Killed only while it is still this process's unreaped child: a prober
  // that died and was reaped elsewhere (a waitpid(-1) loop) may have had its
  // pid reused.
  if (g_pid > 0 && ::waitpid(g_pid, nullptr, WNOHANG) == 0) {
    ::kill(g_pid, SIGKILL);
    while (::waitpid(g_pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  g_pid = -1;
}

bool StartProber() {
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return false;
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(sv[0]);
    ::close(sv[1]);
    return false;
  }
  if (child == 0) {
    ::close(sv[0]);
    ProberMain(sv[1], parent);
  }
  ::close(sv[1]);
  g_pid = child;
  g_fd = sv[0];
  ++g_started;
  return true;
}

int64_t NowMs() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return int64_t{t.tv_sec} * 1000 + t.tv_nsec / 1000000;
}

enum class Outcome { kDone, kCrashed, kHung, kLost };

// One request to the running prober; *object = the object the worker was
// opening when it was killed or hung ("" if none), *signal = its signal.
Outcome Ask(const std::string& path, std::string* object, int* signal) {
  const uint32_t n = static_cast<uint32_t>(path.size());
  if (!SendAll(g_fd, reinterpret_cast<const char*>(&n), sizeof(n)) || !SendAll(g_fd, path.data(), n))
    return Outcome::kLost;
  std::string line;
  object->clear();
  const int64_t deadline = NowMs() + kTimeoutMs;
  char buf[4096];
  for (;;) {
    const int64_t left = deadline - NowMs();
    pollfd p = {g_fd, POLLIN, 0};
    const int r = left > 0 ? ::poll(&p, 1, static_cast<int>(left)) : 0;
    if (r < 0 && errno == EINTR) continue;
    if (r == 0) return Outcome::kHung;
    const ssize_t got = ::recv(g_fd, buf, sizeof(buf), 0);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return Outcome::kLost;
    for (ssize_t i = 0; i < got; ++i) {
      if (buf[i] != '\n') {
        line += buf[i];
        continue;
      }
      if (!line.empty() && line[0] == 'O') *object = line.substr(1);
      if (line == "D") object->clear();
      if (!line.empty() && line[0] == 'Z') {
        *signal = std::atoi(line.c_str() + 1);
        return *signal == 0 ? Outcome::kDone : Outcome::kCrashed;
      }
      line.clear();
    }
  }
}

}  // namespace

uint64_t ProbersStarted() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_started;
}

Status ProbeFile(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  struct stat st;
  const bool keyed = ::stat(path.c_str(), &st) == 0;
  const FileKey key(st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec);
  if (keyed && g_passed->count(key)) return Status::Ok();
  std::string object;
  int sig = 0;
  Outcome o = Outcome::kLost;
  // No prober yet, or one that died since the last request: start one (once).
  for (int attempt = 0; attempt < 2 && o == Outcome::kLost; ++attempt) {
    if (g_pid < 0 && !StartProber()) return Status::Ok();  // no process to spare: unchecked
    o = Ask(path, &object, &sig);
    if (o == Outcome::kLost || o == Outcome::kHung) StopProber();
  }
  if (o == Outcome::kLost) return Status::Ok();  // could not be checked
  const std::string what = object.empty() ? std::string("opening the file") : "opening '" + object + "'";
  if (o == Outcome::kHung)
    return Status::Error(path + ": damaged HDF5 file: libhdf5 did not finish " + what + " within " +
                         std::to_string(kTimeoutMs / 1000) + " s");
  if (o == Outcome::kCrashed && sig < 0) return Status::Ok();  // no worker could be started: unchecked
  if (o == Outcome::kCrashed && sig >= 1000)
    return Status::Error(path + ": damaged HDF5 file: libhdf5 failed (its process exited with status " +
                         std::to_string(sig - 1000) + ") " + what);
  if (o == Outcome::kCrashed)
    return Status::Error(path + ": damaged HDF5 file: libhdf5 crashed (" + std::string(strsignal(sig)) +
                         ") " + what);
  if (keyed) g_passed->insert(key);
  return Status::Ok();
}

}  // namespace h5
}  // namespace evtrack
