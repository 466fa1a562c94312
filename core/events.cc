#include "core/events.h"

#include <algorithm>
#include <numeric>

namespace evtrack {

void EventStream::Reserve(size_t n) {
  x_.reserve(n);
  y_.reserve(n);
  t_.reserve(n);
  p_.reserve(n);
}

void EventStream::Clear() {
  x_.clear();
  y_.clear();
  t_.clear();
  p_.clear();
}

void EventStream::Append(const EventView& v) {
  x_.insert(x_.end(), v.x, v.x + v.size);
  y_.insert(y_.end(), v.y, v.y + v.size);
  t_.insert(t_.end(), v.t_ns, v.t_ns + v.size);
  p_.insert(p_.end(), v.polarity, v.polarity + v.size);
}

bool EventStream::IsTimeSorted() const { return std::is_sorted(t_.begin(), t_.end()); }

void EventStream::SortByTime() {
  if (IsTimeSorted()) return;
  std::vector<size_t> idx(size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return t_[a] < t_[b]; });
  EventStream out;
  out.Reserve(size());
  for (size_t i : idx) out.Append(x_[i], y_[i], t_[i], p_[i]);
  *this = std::move(out);
}

size_t EventStream::LowerBound(int64_t t_ns) const {
  return std::lower_bound(t_.begin(), t_.end(), t_ns) - t_.begin();
}

size_t EventStream::UpperBound(int64_t t_ns) const {
  return std::upper_bound(t_.begin(), t_.end(), t_ns) - t_.begin();
}

EventView EventStream::SliceIndex(size_t begin, size_t end) const {
  end = std::min(end, size());
  begin = std::min(begin, end);
  EventView v;
  if (begin == end) return v;
  v.x = x_.data() + begin;
  v.y = y_.data() + begin;
  v.t_ns = t_.data() + begin;
  v.polarity = p_.data() + begin;
  v.size = end - begin;
  return v;
}

EventView EventStream::SliceTime(int64_t t0_ns, int64_t t1_ns) const {
  if (t1_ns <= t0_ns) return EventView();
  return SliceIndex(LowerBound(t0_ns), LowerBound(t1_ns));
}

EventView EventStream::LatestBefore(int64_t t_ns, size_t n) const {
  const size_t end = UpperBound(t_ns);
  const size_t begin = end > n ? end - n : 0;
  return SliceIndex(begin, end);
}

void EventStream::EraseBefore(int64_t t_ns) {
  const size_t k = LowerBound(t_ns);
  if (k == 0) return;
  x_.erase(x_.begin(), x_.begin() + k);
  y_.erase(y_.begin(), y_.begin() + k);
  t_.erase(t_.begin(), t_.begin() + k);
  p_.erase(p_.begin(), p_.begin() + k);
}

void EventStream::KeepLatest(size_t n) {
  if (size() <= n) return;
  const size_t k = size() - n;
  x_.erase(x_.begin(), x_.begin() + k);
  y_.erase(y_.begin(), y_.begin() + k);
  t_.erase(t_.begin(), t_.begin() + k);
  p_.erase(p_.begin(), p_.begin() + k);
}

size_t EventStream::CountPositive() const {
  return static_cast<size_t>(std::count(p_.begin(), p_.end(), uint8_t{1}));
}

}  // namespace evtrack
