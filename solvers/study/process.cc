#include "solvers/study/process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace evtrack {

Status SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path, pid_t* pid) {
  if (argv.empty()) return Status::Error("spawn: empty command");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawnp(pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return Status::Error("cannot start '" + argv[0] + "': " + std::strerror(rc));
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
