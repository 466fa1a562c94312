// evtrack eval --gt GT --est EST: ATE / RPE of an estimate against ground truth.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/eval/trajectory_error.h"
#include "core/io/tum.h"

DEFINE_string(gt, "", "ground-truth trajectory (TUM: t tx ty tz qx qy qz qw)");
DEFINE_string(est, "", "estimated trajectory (TUM)");
DEFINE_string(align, "se3", "alignment before ATE: se3 | sim3 | posyaw | none");
DEFINE_double(max_dt, 0.02, "largest time difference [s] of an associated pose pair");
DEFINE_string(assoc, "unique",
              "association: unique (rpg_trajectory_evaluation: one-to-one, closest first, |dt| < max-dt) | "
              "nearest (evo: nearest stamp for each pose of the shorter trajectory, |dt| <= max-dt)");
DEFINE_double(rpe_delta, 1.0, "RPE over pose pairs this many seconds apart");
DEFINE_double(rpe_delta_m, -1, "if > 0: RPE over pose pairs this many metres of ground-truth path apart");

namespace evtrack {
namespace app {
namespace {

int RunEval(const std::vector<std::string>& args) {
  if (!args.empty()) return Fail("eval", "unexpected argument '" + args[0] + "' (see evtrack eval --help)");
  if (FLAGS_gt.empty() || FLAGS_est.empty()) return Fail("eval", "both --gt and --est are required");
  TrajectoryEvalOptions o;
  if (!ParseAlignmentMethod(FLAGS_align, &o.align))
    return Fail("eval", "--align: unknown method '" + FLAGS_align + "' (se3, sim3, posyaw, none)");
  if (!ParseAssociationRule(FLAGS_assoc, &o.assoc))
    return Fail("eval", "--assoc: unknown rule '" + FLAGS_assoc + "' (unique, nearest)");
  o.max_dt_s = FLAGS_max_dt;
  o.rpe_delta_s = FLAGS_rpe_delta;
  o.rpe_delta_m = FLAGS_rpe_delta_m;
  std::string why;
  if (!o.Check(&why)) return Fail("eval", why);
  Trajectory gt, est;
  Status s = ReadTum(FLAGS_gt, &gt);
  if (!s.ok()) return Fail("eval", s.message());
  s = ReadTum(FLAGS_est, &est);
  if (!s.ok()) return Fail("eval", s.message());
  TrajectoryErrors e;
  s = EvaluateTrajectory(gt, est, o, &e);
  if (!s.ok()) return Fail("eval", FLAGS_est + " vs " + FLAGS_gt + ": " + s.message());

  const bool has_rpe = e.rpe_pairs > 0;
  if (FLAGS_json) {
    nlohmann::json j;
    j["gt"] = FLAGS_gt;
    j["est"] = FLAGS_est;
    j["align"] = AlignmentMethodName(o.align);
    j["assoc"] = AssociationRuleName(o.assoc);
    j["max_dt_s"] = o.max_dt_s;
    j["gt_poses"] = e.gt_poses;
    j["est_poses"] = e.est_poses;
    j["matched_poses"] = e.matched_poses;
    j["ate_rmse_m"] = e.ate_rmse_m;
    j["ate_mean_m"] = e.ate_mean_m;
    j["ate_median_m"] = e.ate_median_m;
    j["ate_max_m"] = e.ate_max_m;
    j["rot_rmse_deg"] = e.rot_rmse_deg;
    j["scale"] = e.alignment.scale;
    if (o.rpe_delta_m > 0) {
      j["rpe_delta_m"] = o.rpe_delta_m;
    } else {
      j["rpe_delta_s"] = o.rpe_delta_s;
    }
    j["rpe_pairs"] = e.rpe_pairs;
    // No pair at the requested delta: null, not a made-up number.
    j["rpe_trans_rmse_m"] = has_rpe ? nlohmann::json(e.rpe_trans_rmse_m) : nlohmann::json(nullptr);
    j["rpe_rot_rmse_deg"] = has_rpe ? nlohmann::json(e.rpe_rot_rmse_deg) : nlohmann::json(nullptr);
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("%s vs %s\n", FLAGS_est.c_str(), FLAGS_gt.c_str());
  std::printf("  matched poses: %zu of %zu estimated, %zu ground truth (%s, max-dt %.4g s)\n",
              e.matched_poses, e.est_poses, e.gt_poses, AssociationRuleName(o.assoc), o.max_dt_s);
  std::printf("  alignment:     %s%s\n", AlignmentMethodName(o.align),
              o.align == AlignmentMethod::kSim3
                  ? (" (scale " + std::to_string(e.alignment.scale) + ")").c_str()
                  : "");
  std::printf("  ATE [m]:       rmse %.4f  mean %.4f  median %.4f  max %.4f\n", e.ate_rmse_m, e.ate_mean_m,
              e.ate_median_m, e.ate_max_m);
  std::printf("  rotation:      rmse %.3f deg\n", e.rot_rmse_deg);
  const std::string delta =
      o.rpe_delta_m > 0 ? std::to_string(o.rpe_delta_m) + " m" : std::to_string(o.rpe_delta_s) + " s";
  if (has_rpe) {
    std::printf("  RPE (%s):  translation rmse %.4f m  rotation rmse %.3f deg  (%zu pairs)\n", delta.c_str(),
                e.rpe_trans_rmse_m, e.rpe_rot_rmse_deg, e.rpe_pairs);
  } else {
    std::printf("  RPE (%s):  no pose pair this far apart\n", delta.c_str());
  }
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kEval, {"eval",
            "ATE / RPE of an estimated trajectory against ground truth",
            "evtrack eval --gt GT.txt --est EST.txt [--align se3|sim3|posyaw|none] "
            "[--max-dt 0.02]\n    [--assoc unique|nearest] [--rpe-delta S | --rpe-delta-m D] "
            "[--json]\n\n"
            "Associates stamps (rpg_trajectory_evaluation's or evo's rule), aligns all matched\n"
            "poses (Umeyama), prints ATE (translation RMSE/mean/median/max, rotation RMSE) and\n"
            "RPE. Refuses fewer than 3 matched poses and unsorted stamps.",
            {"gt", "est", "align", "max_dt", "assoc", "rpe_delta", "rpe_delta_m"},
            &RunEval});

}  // namespace app
}  // namespace evtrack
