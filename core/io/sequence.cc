#include "core/io/sequence.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>

namespace evtrack {

Status ForEachEventChunk(EventSource* src, int64_t t_begin_ns, int64_t step_ns,
                         const std::function<Status(const EventStream& chunk)>& fn, int64_t t_stop_ns) {
  if (step_ns <= 0) step_ns = 1;
  EventStream chunk;
  int64_t t = t_begin_ns;
  bool peek = true;  // at the start and after an empty chunk
  while (!src->Done() && t < t_stop_ns) {
    if (peek) {
      bool has = false;
      int64_t next = 0;
      EVTRACK_RETURN_IF_ERROR(src->PeekNextTime(&has, &next));
      if (has && next > t) t = next;  // jump over a stretch without events
    }
    if (t >= t_stop_ns) break;
    const int64_t t_end = std::min(t_stop_ns, t > INT64_MAX - step_ns ? INT64_MAX : t + step_ns);
    chunk.Clear();
    EVTRACK_RETURN_IF_ERROR(src->ReadUntil(t_end, &chunk));
    if (!chunk.empty()) EVTRACK_RETURN_IF_ERROR(fn(chunk));
    peek = chunk.empty();
    if (t_end == INT64_MAX) break;
    t = t_end;
  }
  return Status::Ok();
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
