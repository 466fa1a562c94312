#include "core/config.h"

#include <cstdint>
#include <fstream>
#include <sstream>

namespace evtrack {

YamlReader YamlReader::FromFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  return FromString(ss.str(), path);
}

YamlReader YamlReader::FromString(const std::string& text, const std::string& name) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(name + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) throw Error(name + ": expected a YAML map at the top level");
  return YamlReader(node, name);
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string prefix)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)) {}

bool YamlReader::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

void YamlReader::Fail(const std::string& key, const std::string& why) const {
  throw Error(file_ + ": " + KeyError(FullKey(key), why));
}

namespace {
std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

template <typename T>
bool Convert(const YAML::Node& n, T* out) {
  if (!n.IsScalar()) return false;
  try {
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

template <typename T>
const char* TypeName();
template <>
const char* TypeName<bool>() {
  return "true or false";
}
template <>
const char* TypeName<int>() {
  return "an integer";
}
template <>
const char* TypeName<int64_t>() {
  return "an integer";
}
template <>
const char* TypeName<uint64_t>() {
  return "a non-negative integer";
}
template <>
const char* TypeName<double>() {
  return "a number";
}
template <>
const char* TypeName<std::string>() {
  return "a string";
}
}  // namespace

template <typename T>
void YamlReader::Get(const std::string& key, T* value) {
  used_.insert(key);
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  T v;
  if (!Convert(n, &v)) Fail(key, std::string("expected ") + TypeName<T>() + ", got " + Describe(n));
  *value = v;
}

template <typename E>
static void GetVector(YamlReader* r, const YAML::Node& n, const std::string& key, std::vector<E>* value) {
  if (!n.IsSequence())
    r->Fail(key, std::string("expected a list of ") + TypeName<E>() + ", got " + Describe(n));
  std::vector<E> out;
  for (size_t i = 0; i < n.size(); ++i) {
    E e;
    if (!Convert(n[i], &e))
      r->Fail(key + "[" + std::to_string(i) + "]",
              std::string("expected ") + TypeName<E>() + ", got " + Describe(n[i]));
    out.push_back(e);
  }
  *value = out;
}

template <>
void YamlReader::Get(const std::string& key, std::vector<double>* value) {
  used_.insert(key);
  if (Has(key)) GetVector(this, node_[key], key, value);
}
template <>
void YamlReader::Get(const std::string& key, std::vector<int>* value) {
  used_.insert(key);
  if (Has(key)) GetVector(this, node_[key], key, value);
}
template <>
void YamlReader::Get(const std::string& key, std::vector<std::string>* value) {
  used_.insert(key);
  if (Has(key)) GetVector(this, node_[key], key, value);
}

template void YamlReader::Get<bool>(const std::string&, bool*);
template void YamlReader::Get<int>(const std::string&, int*);
template void YamlReader::Get<int64_t>(const std::string&, int64_t*);
template void YamlReader::Get<uint64_t>(const std::string&, uint64_t*);
template void YamlReader::Get<double>(const std::string&, double*);
template void YamlReader::Get<std::string>(const std::string&, std::string*);

YamlReader YamlReader::Child(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return YamlReader(YAML::Node(YAML::NodeType::Map), file_, FullKey(key));
  const YAML::Node n = node_[key];
  if (!n.IsMap()) Fail(key, "expected a map, got " + Describe(n));
  return YamlReader(n, file_, FullKey(key));
}

void YamlReader::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A YAML complex key ("? [a, b]: ...") is no key of ours (it has no string form).
    if (!kv.first.IsScalar()) Fail("?", "a map key must be a plain name, got " + Describe(kv.first));
    const std::string k = kv.first.as<std::string>();
    if (!used_.count(k)) Fail(k, "is not a known key");
  }
}

std::string ToYamlString(const YAML::Node& node) {
  YAML::Emitter e;
  e << node;
  return e.c_str();
}

}  // namespace evtrack
