#pragma once
// Time association of an estimated trajectory with ground truth, following
// the two tools people compare against, rule for rule:
//
//  * kUnique (rpg_trajectory_evaluation, associate_timestamps.py): every pair
//    (est i, gt j) with |t_est_i - t_gt_j| < max_dt (strict) is a candidate;
//    candidates are taken greedily in increasing (|dt|, i, j) order, each pose
//    of either trajectory used at most once. Matches are returned sorted by i.
//  * kNearest (evo, sync.associate_trajectories): the shorter trajectory is
//    walked (the estimate when both have the same length, the ground truth if
//    it is strictly shorter); for each of its poses the pose of the other
//    trajectory with the nearest stamp is taken (the first one on a tie) and
//    kept if |dt| <= max_dt (inclusive). A pose of the longer trajectory may
//    be matched more than once.
//
// Stamps are int64 ns, so the comparisons are exact (no float rounding).
// Both trajectories must be sorted (strictly increasing stamps).
#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

enum class AssociationRule { kUnique, kNearest };

// "unique" | "nearest"; false for anything else.
bool ParseAssociationRule(const std::string& name, AssociationRule* rule);
const char* AssociationRuleName(AssociationRule rule);

struct PoseMatch {
  size_t est_index = 0;
  size_t gt_index = 0;
};

// Matches sorted by est_index (then gt_index). Requires sorted inputs
// (CHECKed: callers validate at the boundary).
std::vector<PoseMatch> AssociatePoses(const Trajectory& est, const Trajectory& gt, int64_t max_dt_ns,
                                      AssociationRule rule);

}  // namespace evtrack
