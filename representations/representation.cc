#include "representations/representation.h"

#include <glog/logging.h>

#include <map>
#include <mutex>

#include "core/status.h"

namespace evtrack {
namespace {

std::map<std::string, RepresentationFactory>& Registry() {
  static std::map<std::string, RepresentationFactory> registry;
  return registry;
}

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

// True on the thread running RegisterBuiltinRepresentations (so that its
// RegisterRepresentation calls do not re-enter EnsureBuiltins).
thread_local bool registering_builtins = false;

void EnsureBuiltins() {
  static std::once_flag once;
  std::call_once(once, [] {
    registering_builtins = true;
    RegisterBuiltinRepresentations();
    registering_builtins = false;
  });
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

void RegisterRepresentation(const std::string& name, RepresentationFactory factory) {
  CHECK(factory) << "null factory for representation '" << name << "'";
  if (!registering_builtins) EnsureBuiltins();  // user names never shadow built-ins
  std::lock_guard<std::mutex> lock(RegistryMutex());
  CHECK(Registry().emplace(name, std::move(factory)).second)
      << "representation '" << name << "' registered twice";
}

std::vector<std::string> RepresentationNames() {
  EnsureBuiltins();
  std::lock_guard<std::mutex> lock(RegistryMutex());
  std::vector<std::string> names;
  for (const auto& kv : Registry()) names.push_back(kv.first);
  return names;
}

std::unique_ptr<Representation> CreateRepresentation(const std::string& name, YamlReader* options,
                                                     const StereoRig& rig, CameraSide side) {
  EnsureBuiltins();
  RepresentationFactory factory;
  {
    std::lock_guard<std::mutex> lock(RegistryMutex());
    const auto it = Registry().find(name);
    if (it != Registry().end()) factory = it->second;
  }
  if (!factory) {
    std::string where = options ? options->file() + ": " : std::string();
    throw Error(where + "unknown representation '" + name + "' (known: " + JoinNames(RepresentationNames()) +
                ")");
  }
  if (rig.rectified.width <= 0 || rig.rectified.height <= 0)
    throw Error("representation '" + name + "': the stereo rig has no rectified camera (size " +
                std::to_string(rig.rectified.width) + "x" + std::to_string(rig.rectified.height) + ")");
  if (side == CameraSide::kRight && !rig.has_right)
    throw Error("representation '" + name + "': right camera requested on a monocular rig");
  return factory(options, rig, side);
}

}  // namespace evtrack
