#pragma once
// A terminal progress bar on stderr: drawn only when stderr is a terminal
// (tests and logs stay clean), at most ~10 redraws per second.
#include <chrono>
#include <cstdint>
#include <string>

namespace evtrack {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total, bool enabled = true);
  ~ProgressBar();
  void Update(int64_t done);
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
  void Draw(int64_t done);
};

}  // namespace evtrack
