#pragma once
// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), in ms: the *_ms
// timings evtrack reports are CPU time of the one working thread, so they
// measure the work on one core even on a loaded machine.
#include <ctime>

namespace evtrack {

inline double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Thread CPU ms elapsed since construction (or the last Restart).
class CpuTimer {
 public:
  CpuTimer() : t0_(ThreadCpuMs()) {}
  double ElapsedMs() const { return ThreadCpuMs() - t0_; }
  void Restart() { t0_ = ThreadCpuMs(); }

 private:
  double t0_;
};

}  // namespace evtrack
