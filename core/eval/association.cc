#include "core/eval/association.h"

#include <glog/logging.h>

#include <algorithm>
#include <tuple>

namespace evtrack {

bool ParseAssociationRule(const std::string& name, AssociationRule* rule) {
  if (name == "unique") {
    *rule = AssociationRule::kUnique;
  } else if (name == "nearest") {
    *rule = AssociationRule::kNearest;
  } else {
    return false;
  }
  return true;
}

const char* AssociationRuleName(AssociationRule rule) {
  return rule == AssociationRule::kUnique ? "unique" : "nearest";
}

namespace {

int64_t AbsDiff(int64_t a, int64_t b) { return a > b ? a - b : b - a; }

// rpg: greedy one-to-one, closest pairs first, |dt| < max_dt.
std::vector<PoseMatch> AssociateUnique(const Trajectory& est, const Trajectory& gt, int64_t max_dt_ns) {
  // Candidates (|dt|, i, j). Both lists are sorted, so the candidates of est
  // pose i lie in a window of gt that only moves forward.
  std::vector<std::tuple<int64_t, size_t, size_t>> candidates;
  size_t j0 = 0;
  for (size_t i = 0; i < est.size(); ++i) {
    const int64_t t = est[i].t_ns;
    while (j0 < gt.size() && gt[j0].t_ns <= t - max_dt_ns) ++j0;
    for (size_t j = j0; j < gt.size() && gt[j].t_ns < t + max_dt_ns; ++j) {
      const int64_t d = AbsDiff(t, gt[j].t_ns);
      if (d < max_dt_ns) candidates.emplace_back(d, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<char> est_used(est.size(), 0), gt_used(gt.size(), 0);
  std::vector<PoseMatch> matches;
  for (const auto& c : candidates) {
    const size_t i = std::get<1>(c), j = std::get<2>(c);
    if (est_used[i] || gt_used[j]) continue;
    est_used[i] = gt_used[j] = 1;
    matches.push_back({i, j});
  }
  std::sort(matches.begin(), matches.end(), [](const PoseMatch& a, const PoseMatch& b) {
    return std::tie(a.est_index, a.gt_index) < std::tie(b.est_index, b.gt_index);
  });
  return matches;
}

// Index of the stamp in `stamps` nearest to t (first one on a tie), as numpy's
// argmin over |stamps - t|.
size_t NearestIndex(const Trajectory& traj, int64_t t) {
  const auto& p = traj.poses();
  auto it =
      std::lower_bound(p.begin(), p.end(), t, [](const StampedPose& a, int64_t v) { return a.t_ns < v; });
  if (it == p.end()) return p.size() - 1;
  const size_t hi = static_cast<size_t>(it - p.begin());
  if (hi == 0) return 0;
  const size_t lo = hi - 1;
  // Sorted strictly, so at most one index on each side; ties go to the lower.
  return AbsDiff(p[lo].t_ns, t) <= AbsDiff(p[hi].t_ns, t) ? lo : hi;
}

// evo: walk the shorter trajectory (traj_2 = est when lengths are equal).
std::vector<PoseMatch> AssociateNearest(const Trajectory& est, const Trajectory& gt, int64_t max_dt_ns) {
  std::vector<PoseMatch> matches;
  if (est.empty() || gt.empty()) return matches;
  const bool est_longer = est.size() > gt.size();  // evo: traj_1 = gt (reference), traj_2 = est
  if (est_longer) {
    for (size_t j = 0; j < gt.size(); ++j) {
      const size_t i = NearestIndex(est, gt[j].t_ns);
      if (AbsDiff(est[i].t_ns, gt[j].t_ns) <= max_dt_ns) matches.push_back({i, j});
    }
  } else {
    for (size_t i = 0; i < est.size(); ++i) {
      const size_t j = NearestIndex(gt, est[i].t_ns);
      if (AbsDiff(est[i].t_ns, gt[j].t_ns) <= max_dt_ns) matches.push_back({i, j});
    }
  }
  std::stable_sort(matches.begin(), matches.end(), [](const PoseMatch& a, const PoseMatch& b) {
    return std::tie(a.est_index, a.gt_index) < std::tie(b.est_index, b.gt_index);
  });
  return matches;
}

}  // namespace

std::vector<PoseMatch> AssociatePoses(const Trajectory& est, const Trajectory& gt, int64_t max_dt_ns,
                                      AssociationRule rule) {
  CHECK(est.IsSorted()) << "AssociatePoses: estimate stamps must be strictly increasing";
  CHECK(gt.IsSorted()) << "AssociatePoses: ground-truth stamps must be strictly increasing";
  CHECK_GE(max_dt_ns, 0);
  return rule == AssociationRule::kUnique ? AssociateUnique(est, gt, max_dt_ns)
                                          : AssociateNearest(est, gt, max_dt_ns);
}

}  // namespace evtrack
