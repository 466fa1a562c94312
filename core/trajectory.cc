#include "core/trajectory.h"

#include <algorithm>

#include "core/time.h"

namespace evtrack {

bool Trajectory::IsSorted() const {
  for (size_t i = 1; i < poses_.size(); ++i)
    if (poses_[i].t_ns <= poses_[i - 1].t_ns) return false;
  return true;
}

void Trajectory::SortByTime() {
  std::stable_sort(poses_.begin(), poses_.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
}

double Trajectory::DurationSec() const {
  if (poses_.size() < 2) return 0.0;
  // Stamps of the readers' range (+-9.2e9 s) can differ by more than int64
  // holds (found by tests/fuzz): then the difference is taken in double.
  int64_t d;
  if (__builtin_sub_overflow(poses_.back().t_ns, poses_.front().t_ns, &d))
    return (static_cast<double>(poses_.back().t_ns) - static_cast<double>(poses_.front().t_ns)) * 1e-9;
  return NsToSec(d);
}

double Trajectory::PathLengthM() const {
  double s = 0;
  for (size_t i = 1; i < poses_.size(); ++i)
    s += (poses_[i].T_world_cam.translation() - poses_[i - 1].T_world_cam.translation()).norm();
  return s;
}

bool Trajectory::Interpolate(int64_t t_ns, SE3* T_world_cam) const {
  if (poses_.empty() || t_ns < poses_.front().t_ns || t_ns > poses_.back().t_ns) return false;
  auto it = std::lower_bound(poses_.begin(), poses_.end(), t_ns,
                             [](const StampedPose& p, int64_t t) { return p.t_ns < t; });
  if (it->t_ns == t_ns) {
    *T_world_cam = it->T_world_cam;
    return true;
  }
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  const double alpha = static_cast<double>(t_ns - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  *T_world_cam = evtrack::Interpolate(a.T_world_cam, b.T_world_cam, alpha);
  return true;
}

}  // namespace evtrack
