#include "solvers/study/process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace evtrack {

Status SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path, pid_t* pid) {
  if (argv.empty()) return Status::Error("spawn: empty command");
  // Everything the child needs is prepared before fork (no allocation after).
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) return Status::Error(log_path + ": cannot create log file: " + std::strerror(errno));
  int err_pipe[2];  // the child reports a failed exec through it (closed on exec)
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(log);
    return Status::Error(std::string("spawn: pipe: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    const int e = errno;
    ::close(log);
    ::close(err_pipe[0]);
    ::close(err_pipe[1]);
    return Status::Error("cannot start '" + argv[0] + "': fork: " + std::strerror(e));
  }
  if (child == 0) {
    // A run must not outlive its sweep (kill -9 of the sweep included): the
    // kernel kills the child when the parent dies.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd < 0 || ::dup2(null_fd, 0) < 0 || ::dup2(log, 1) < 0 || ::dup2(log, 2) < 0) ::_exit(127);
    ::execvp(args[0], args.data());
    const int e = errno;
    if (::write(err_pipe[1], &e, sizeof(e)) < 0) ::_exit(127);
    ::_exit(127);
  }
  ::close(log);
  ::close(err_pipe[1]);
  int e = 0;
  ssize_t n;
  do {
    n = ::read(err_pipe[0], &e, sizeof(e));
  } while (n < 0 && errno == EINTR);
  ::close(err_pipe[0]);
  if (n == sizeof(e)) {
    int status;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    return Status::Error("cannot start '" + argv[0] + "': " + std::strerror(e));
  }
  *pid = child;
  return Status::Ok();
}

bool WaitAnyChild(pid_t* pid, int* exit_code) {
  int status = 0;
  pid_t p;
  do {
    p = waitpid(-1, &status, 0);
  } while (p < 0 && errno == EINTR);
  if (p < 0) return false;
  *pid = p;
  if (WIFEXITED(status)) {
    *exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    *exit_code = 128 + WTERMSIG(status);
  } else {
    *exit_code = 255;
  }
  return true;
}

int RunProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  pid_t pid;
  if (!SpawnProcess(argv, log_path, &pid).ok()) return -1;
  int status = 0;
  pid_t p;
  do {
    p = waitpid(pid, &status, 0);
  } while (p < 0 && errno == EINTR);
  if (p < 0) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

std::string ShellQuote(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    if (!out.empty()) out += ' ';
    bool plain = !a.empty();
    for (char c : a)
      if (!(isalnum(static_cast<unsigned char>(c)) || std::strchr("-_./=,:@+", c))) plain = false;
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) {
        if (c == '\'') {
          out += "'\\''";
        } else {
          out += c;
        }
      }
      out += '\'';
    }
  }
  return out;
}

}  // namespace evtrack
