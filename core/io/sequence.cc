#include "core/io/sequence.h"

#include <cstdlib>
#include <mutex>

namespace evtrack {

size_t DepthSource::Nearest(int64_t t) const {
  size_t best = 0;
  int64_t best_dt = INT64_MAX;
  for (size_t i = 0; i < size(); ++i) {
    const int64_t dt = std::llabs(t_ns(i) - t);
    if (dt < best_dt) {
      best_dt = dt;
      best = i;
    }
  }
  return best;
}

namespace {
struct Format {
  std::string name;
  SequenceProbeFn probe;
  SequenceOpenFn open;
};
std::vector<Format>& Registry() {
  static std::vector<Format> r;
  return r;
}
void EnsureRegistered() {
  static std::once_flag once;
  std::call_once(once, [] { RegisterAllSequenceFormats(); });
}
}  // namespace

void RegisterSequenceFormat(const std::string& name, SequenceProbeFn probe, SequenceOpenFn open) {
  Registry().push_back({name, std::move(probe), std::move(open)});
}

std::vector<std::string> RegisteredSequenceFormats() {
  EnsureRegistered();
  std::vector<std::string> names;
  for (const Format& f : Registry()) names.push_back(f.name);
  return names;
}

Status OpenSequence(const std::string& path_or_name, const SequenceOpenOptions& options,
                    std::unique_ptr<Sequence>* out) {
  EnsureRegistered();
  for (const Format& f : Registry()) {
    if (f.probe(path_or_name)) return f.open(path_or_name, options, out);
  }
  std::string names;
  for (const Format& f : Registry()) names += (names.empty() ? "" : ", ") + f.name;
  return Status::Error(
      path_or_name +
      ": not a readable sequence (not a built-in name, and no format recognises it; formats: " + names + ")");
}

}  // namespace evtrack
