#pragma once
// Child processes for the sweep: spawn argv with stdout+stderr appended to a
// log file, wait for any of them. Linux (fork + exec, waitpid): a child is
// killed by the kernel when the process that started it dies (even by
// kill -9), so an interrupted sweep leaves no run behind still writing.
#include <sys/types.h>

#include <string>
#include <vector>

#include "core/status.h"

namespace evtrack {

// Starts argv[0] (searched in PATH if it has no '/') with stdin from
// /dev/null and stdout/stderr to log_path (truncated). cwd empty: inherit.
Status SpawnProcess(const std::vector<std::string>& argv, const std::string& log_path, pid_t* pid);

// Blocks until one of our children ends; its exit code (128 + signal if it
// was killed) in *exit_code. False if there is no child left.
bool WaitAnyChild(pid_t* pid, int* exit_code);

// Runs argv to completion; returns its exit code (or -1 if it cannot start).
int RunProcess(const std::vector<std::string>& argv, const std::string& log_path);

// Shell-quoted command line, for logs and job lists.
std::string ShellQuote(const std::vector<std::string>& argv);

}  // namespace evtrack
