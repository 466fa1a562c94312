// `evtrack`: one program, subcommands registered from apps/cmd_*.cc.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/status.h"

namespace evtrack {
namespace app {

std::vector<Command>& MutableCommands() {
  static std::vector<Command> c;
  return c;
}
bool RegisterCommand(Command command) {
  MutableCommands().push_back(std::move(command));
  return true;
}
const std::vector<Command>& Commands() { return MutableCommands(); }

int Fail(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "evtrack %s: error: %s\n", command.c_str(), message.c_str());
  return 1;
}

namespace {

const std::vector<std::string> kCommonFlags = {"json", "verbose", "v", "help"};

void PrintMainHelp(FILE* out) {
  std::fprintf(out,
               "evtrack: event-camera tracking against a semi-dense map (TS / EM / TSEM), ROS-free.\n\n"
               "usage: evtrack <subcommand> [flags]   (evtrack <subcommand> --help for its flags)\n\n"
               "subcommands:\n");
  std::vector<const Command*> sorted;
  for (const Command& c : Commands()) sorted.push_back(&c);
  std::sort(sorted.begin(), sorted.end(),
            [](const Command* a, const Command* b) { return a->name < b->name; });
  for (const Command* c : sorted) std::fprintf(out, "  %-10s %s\n", c->name.c_str(), c->summary.c_str());
  std::fprintf(out, "\ncommon flags: --json (machine-readable output), --verbose or --v=1 (more logging)\n");
}

void PrintCommandHelp(const Command& c, FILE* out) {
  std::fprintf(out, "usage: %s\n\n%s\n\nflags:\n", c.usage.c_str(), c.summary.c_str());
  std::vector<std::string> names = c.flags;
  for (const std::string& n : {std::string("json"), std::string("verbose")})
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  for (const std::string& n : names) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(n.c_str(), &info)) continue;
    std::string def = info.type == "string" ? "\"" + info.default_value + "\"" : info.default_value;
    std::string shown = n;
    std::replace(shown.begin(), shown.end(), '_', '-');
    std::fprintf(out, "  --%-16s %s (%s, default %s)\n", shown.c_str(), info.description.c_str(),
                 info.type.c_str(), def.c_str());
  }
}

std::string FlagName(const char* arg) {
  const char* s = arg;
  while (*s == '-') ++s;
  std::string name(s);
  const size_t eq = name.find('=');
  if (eq != std::string::npos) name = name.substr(0, eq);
  return name;
}

}  // namespace
}  // namespace app
}  // namespace evtrack

int main(int argc, char** argv) {
  using namespace evtrack::app;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    PrintMainHelp(stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("evtrack %s\n", EVTRACK_VERSION);
    return 0;
  }
  const std::string sub = argv[1];
  const Command* cmd = nullptr;
  for (const Command& c : Commands())
    if (c.name == sub) cmd = &c;
  if (!cmd) {
    std::fprintf(stderr, "evtrack: unknown subcommand '%s'\n\n", sub.c_str());
    PrintMainHelp(stderr);
    return 2;
  }
  // Validate flags against the command's list before gflags sees them.
  std::set<std::string> allowed(cmd->flags.begin(), cmd->flags.end());
  allowed.insert(kCommonFlags.begin(), kCommonFlags.end());
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--")) break;
    if (argv[i][0] != '-' || argv[i][1] == '\0') continue;
    if (!std::strcmp(argv[i], "-h") || FlagName(argv[i]) == "help" || FlagName(argv[i]) == "helpfull") {
      PrintCommandHelp(*cmd, stdout);
      return 0;
    }
    std::string name = FlagName(argv[i]);
    std::replace(name.begin(), name.end(), '-', '_');
    // Negative numbers as values (e.g. --start -1) are not flags.
    if (!name.empty() && (std::isdigit(static_cast<unsigned char>(name[0])) || name[0] == '.')) continue;
    bool ok = allowed.count(name) > 0;
    if (!ok && name.rfind("no", 0) == 0) ok = allowed.count(name.substr(2)) > 0;
    if (!ok) {
      std::fprintf(stderr, "evtrack %s: unknown flag '%s'\n\n", sub.c_str(), argv[i]);
      PrintCommandHelp(*cmd, stderr);
      return 2;
    }
  }
  // gflags parses argv[1..] with the subcommand name as argv[0]. Dashes in
  // flag names become underscores (--snapshot-at == --snapshot_at).
  std::vector<std::string> storage;
  storage.push_back("evtrack " + sub);
  bool after_ddash = false;
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") after_ddash = true;
    if (!after_ddash && arg.size() > 2 && arg[0] == '-') {
      const size_t start = arg.find_first_not_of('-');
      const size_t eq = arg.find('=');
      for (size_t k = start; k < std::min(eq, arg.size()); ++k)
        if (arg[k] == '-') arg[k] = '_';
    }
    storage.push_back(arg);
  }
  std::vector<char*> args;
  for (std::string& s : storage) args.push_back(&s[0]);
  int n = static_cast<int>(args.size());
  char** a = args.data();
  gflags::SetUsageMessage(cmd->usage);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = 1;  // warnings and errors only, unless --verbose / --v
  gflags::ParseCommandLineFlags(&n, &a, true);
  if (FLAGS_verbose || FLAGS_v > 0) {
    FLAGS_minloglevel = 0;
    if (FLAGS_v < 1) FLAGS_v = 1;
  }
  google::InitGoogleLogging(argv[0]);
  std::vector<std::string> positional;
  for (int i = 1; i < n; ++i) positional.push_back(a[i]);
  try {
    return cmd->run(positional);
  } catch (const evtrack::Error& e) {
    return Fail(sub, e.what());
  } catch (const std::exception& e) {
    return Fail(sub, std::string("unexpected failure: ") + e.what());
  }
}
