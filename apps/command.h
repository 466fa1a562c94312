#pragma once
// Subcommand registry of the `evtrack` program. Each subcommand lives in its
// own apps/cmd_<name>.cc, defines its gflags there (shared ones are declared
// in apps/common_flags.h) and registers itself:
//
//   EVTRACK_REGISTER_COMMAND(kTrack, {"track", "runs one tracker variant",
//       "evtrack track --config configs/trackers/ts.yaml [--sequence NAME|PATH] --out DIR",
//       {"config", "sequence", "out", "seed"}, &RunTrack});
//
// The dispatcher refuses flags not in the command's list (plus the common
// --help, --json, --verbose, --v), prints `evtrack SUB --help` from the
// listed flags only, parses with gflags and calls run(positional args).
// run returns the exit code; an evtrack::Error thrown from it is printed as
// "evtrack SUB: error: ..." with exit code 1.
#include <functional>
#include <string>
#include <vector>

namespace evtrack {
namespace app {

struct Command {
  std::string name;
  std::string summary;             // one line for `evtrack --help`
  std::string usage;               // synopsis line(s) and description for `evtrack SUB --help`
  std::vector<std::string> flags;  // gflags names this command accepts
  std::function<int(const std::vector<std::string>& positional)> run;
};

bool RegisterCommand(Command command);
const std::vector<Command>& Commands();

// Prints "evtrack SUB: error: message" on stderr; returns 1.
int Fail(const std::string& command, const std::string& message);

}  // namespace app
}  // namespace evtrack

#define EVTRACK_REGISTER_COMMAND(var, ...) \
  static const bool var = ::evtrack::app::RegisterCommand(::evtrack::app::Command __VA_ARGS__)
