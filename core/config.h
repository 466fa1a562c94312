#pragma once
// YAML configuration, read with yaml-cpp into plain Options structs.
//
// Rules (ARCHITECTURE.md): a missing key keeps the struct's default; an
// unknown key, a wrong type or an out-of-range value throws evtrack::Error
// whose message names the file and the full key ("configs/x.yaml: key
// 'tracker.max_iterations': expected an integer, got 'ten'"). Apps catch it
// and exit non-zero.
//
// Every message has one form: "<file>: key '<block>.<name>': <why>".
//
// Pattern for an Options struct: its fields are listed ONCE, in a Fields
// visitor, which Read, ToYaml and anything else that walks the options
// (effective configs, sweep keys) use:
//   struct FooOptions {
//     double decay_s = 0.03;
//     template <class Self, class V> static void Fields(Self& s, V&& v) { v("decay_s", s.decay_s); }
//     void Read(YamlReader& r) { ReadFields(r, this); }      // every key, then Finish()
//     YAML::Node ToYaml() const { return FieldsToYaml(*this); }
//     bool Check(std::string* why) const;  // *why = KeyError("foo.decay_s", "must be > 0")
//   };
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "core/status.h"

namespace evtrack {

class YamlReader {
 public:
  // Loads `path`; throws Error naming the file if it is missing or malformed.
  static YamlReader FromFile(const std::string& path);
  static YamlReader FromString(const std::string& text, const std::string& name = "<string>");
  YamlReader(YAML::Node node, std::string file, std::string prefix = "");

  bool Has(const std::string& key) const;
  // Reads an optional scalar/sequence key into *value (unchanged if absent).
  // Supported: bool, int, int64_t, uint64_t, double, std::string, std::vector<double|int|std::string>.
  template <typename T>
  void Get(const std::string& key, T* value);
  // Reads a required key; throws if absent.
  template <typename T>
  void GetRequired(const std::string& key, T* value) {
    if (!Has(key)) Fail(key, "is required but missing");
    Get(key, value);
  }
  // A nested map (empty reader if absent). Marks `key` as used.
  YamlReader Child(const std::string& key);
  // Throws for the first key of this map that no Get/Child asked for.
  void Finish() const;
  // Throws an out-of-range/invalid error for `key` with `why`.
  [[noreturn]] void Fail(const std::string& key, const std::string& why) const;
  // Marks `key` as known without reading it.
  void Ignore(const std::string& key) { used_.insert(key); }

  const std::string& file() const { return file_; }
  std::string FullKey(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> used_;
};

// "key '<full_key>': <why>" (the file is prepended where the error is thrown).
inline std::string KeyError(const std::string& full_key, const std::string& why) {
  return "key '" + full_key + "': " + why;
}

// Reads every field an Options struct lists in its Fields visitor, then
// Finish() (an unknown key throws).
template <typename Options>
void ReadFields(YamlReader& r, Options* o) {
  Options::Fields(*o, [&r](const char* key, auto& field) { r.Get(key, &field); });
  r.Finish();
}

// The fields of an Options struct as a YAML map (effective configuration).
template <typename Options>
YAML::Node FieldsToYaml(const Options& o) {
  YAML::Node n(YAML::NodeType::Map);
  Options::Fields(o, [&n](const char* key, const auto& field) { n[key] = field; });
  return n;
}

// Converts an Options struct's Check() into a thrown Error naming the file.
template <typename Options>
void CheckOrThrow(const Options& o, const std::string& file) {
  std::string why;
  if (!o.Check(&why)) throw Error(file + ": " + why);
}

// Emits YAML for the effective configuration of a run.
std::string ToYamlString(const YAML::Node& node);

}  // namespace evtrack
