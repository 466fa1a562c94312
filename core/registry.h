#pragma once
// NamedRegistry: the "strategies by name" mechanism (STYLE.md 6). A module
// keeps one registry of factories; its built-ins are registered lazily by
// one function (the module's one list of built-ins), and user code may add
// its own with Register() before the first Create. Not thread-safe for
// registration; lookups after registration are.
#include <glog/logging.h>

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace evtrack {

template <typename Factory>
class NamedRegistry {
 public:
  // `what` names the kind in messages ("map source"); `builtins` registers
  // the built-in entries (called once, on first use).
  NamedRegistry(std::string what, std::function<void(NamedRegistry*)> builtins)
      : what_(std::move(what)), builtins_(std::move(builtins)) {}

  // CHECK-fails on a duplicate name (two strategies must not share one).
  void Register(const std::string& name, Factory factory) {
    if (!in_builtins_) EnsureBuiltins();
    CHECK(entries_.emplace(name, std::move(factory)).second) << what_ << " '" << name << "' registered twice";
  }
  // nullptr if unknown.
  const Factory* Find(const std::string& name) {
    EnsureBuiltins();
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }
  std::vector<std::string> Names() {
    EnsureBuiltins();
    std::vector<std::string> names;
    for (const auto& kv : entries_) names.push_back(kv.first);
    return names;
  }
  // "unknown map source 'x' (known: a|b)".
  std::string UnknownMessage(const std::string& name) {
    std::string known;
    for (const std::string& n : Names()) known += (known.empty() ? "" : "|") + n;
    return "unknown " + what_ + " '" + name + "' (known: " + known + ")";
  }

 private:
  void EnsureBuiltins() {
    std::call_once(once_, [this] {
      if (builtins_) {
        in_builtins_ = true;
        builtins_(this);
        in_builtins_ = false;
      }
    });
  }
  std::string what_;
  std::function<void(NamedRegistry*)> builtins_;
  std::map<std::string, Factory> entries_;
  std::once_flag once_;
  bool in_builtins_ = false;
};

}  // namespace evtrack
