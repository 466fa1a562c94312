#pragma once
// Events as a structure of arrays: x (u16), y (u16), t_ns (i64), polarity (u8)
// = 13 bytes per event, so a 30 M-event stream takes ~390 MB.
// Pixel convention: x = column, y = row. Polarity: 1 = ON (brightness up).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evtrack {

struct Event {
  uint16_t x = 0;
  uint16_t y = 0;
  int64_t t_ns = 0;
  uint8_t polarity = 0;  // 1 = ON, 0 = OFF
};

// A read-only view of a contiguous range [begin, end) of an EventStream. It
// does not own the data and is invalidated by any change to the stream.
struct EventView {
  const uint16_t* x = nullptr;
  const uint16_t* y = nullptr;
  const int64_t* t_ns = nullptr;
  const uint8_t* polarity = nullptr;
  size_t size = 0;
  bool empty() const { return size == 0; }
  Event operator[](size_t i) const { return Event{x[i], y[i], t_ns[i], polarity[i]}; }
};

class EventStream {
 public:
  EventStream() = default;

  void Reserve(size_t n);
  void Clear();
  void Append(uint16_t x, uint16_t y, int64_t t_ns, uint8_t polarity) {
    x_.push_back(x);
    y_.push_back(y);
    t_.push_back(t_ns);
    p_.push_back(polarity);
  }
  void Append(const Event& e) { Append(e.x, e.y, e.t_ns, e.polarity); }
  void Append(const EventView& v);

  size_t size() const { return t_.size(); }
  bool empty() const { return t_.empty(); }
  Event operator[](size_t i) const { return Event{x_[i], y_[i], t_[i], p_[i]}; }
  int64_t t_front_ns() const { return t_.front(); }
  int64_t t_back_ns() const { return t_.back(); }

  const std::vector<uint16_t>& x() const { return x_; }
  const std::vector<uint16_t>& y() const { return y_; }
  const std::vector<int64_t>& t_ns() const { return t_; }
  const std::vector<uint8_t>& polarity() const { return p_; }

  // True if timestamps never decrease.
  bool IsTimeSorted() const;
  // Stable sort by time (for sources that deliver slightly out of order).
  void SortByTime();

  // Index of the first event with t >= t_ns (O(log n)).
  size_t LowerBound(int64_t t_ns) const;
  // Index of the first event with t > t_ns (O(log n)).
  size_t UpperBound(int64_t t_ns) const;

  // Events with t0_ns <= t < t1_ns.
  EventView SliceTime(int64_t t0_ns, int64_t t1_ns) const;
  // The latest n events with t <= t_ns (fewer if the stream has fewer).
  EventView LatestBefore(int64_t t_ns, size_t n) const;
  // Events [begin, end) by index.
  EventView SliceIndex(size_t begin, size_t end) const;
  EventView All() const { return SliceIndex(0, size()); }

  // Drops every event with t < t_ns (keeps memory bounded while streaming).
  void EraseBefore(int64_t t_ns);
  // Drops the oldest events so that at most n remain.
  void KeepLatest(size_t n);
  // Drops the newest events so that at most n remain (keeps [0, n)).
  void Truncate(size_t n) {
    if (n >= size()) return;
    x_.resize(n);
    y_.resize(n);
    t_.resize(n);
    p_.resize(n);
  }

  size_t CountPositive() const;

 private:
  std::vector<uint16_t> x_, y_;
  std::vector<int64_t> t_;
  std::vector<uint8_t> p_;
};

}  // namespace evtrack
