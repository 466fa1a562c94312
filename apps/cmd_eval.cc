// evtrack eval --gt GT --est EST: ATE / RPE of an estimate against ground truth.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/eval/rpg_relative_error.h"
#include "core/eval/trajectory_error.h"
#include "core/io/rpg_results.h"
#include "core/io/tum.h"
#include "core/time.h"
#include "solvers/frame_record.h"

DEFINE_string(gt, "", "ground-truth trajectory (TUM: t tx ty tz qx qy qz qw)");
DEFINE_string(est, "", "estimated trajectory (TUM)");
DEFINE_string(align, "se3", "alignment before ATE: se3 | sim3 | posyaw | none");
DEFINE_double(max_dt, 0.02, "largest time difference [s] of an associated pose pair");
DEFINE_string(assoc, "unique",
              "association: unique (rpg_trajectory_evaluation: one-to-one, closest first, |dt| < max-dt) | "
              "nearest (evo: nearest stamp for each pose of the shorter trajectory, |dt| <= max-dt)");
DEFINE_double(rpe_delta, 1.0, "RPE over pose pairs this many seconds apart");
DEFINE_double(rpe_delta_m, -1, "if > 0: RPE over pose pairs this many metres of ground-truth path apart");
DEFINE_string(
    rpe_distances, "auto",
    "rpg_trajectory_evaluation's relative error at these sub-trajectory lengths [m]: auto (10..50 % "
    "of the ground-truth length, truncated to cm) | D1,D2,...");
DEFINE_string(start_time, "",
              "evaluate only ground-truth stamps >= this absolute time [s] (rpg's start_time_sec)");
DEFINE_string(end_time, "",
              "evaluate only ground-truth stamps <= this absolute time [s] (rpg's end_time_sec)");
DEFINE_string(export_rpg, "",
              "also write DIR/stamped_traj_estimate.txt, stamped_groundtruth.txt, eval_cfg.yaml (and "
              "start_end_time.yaml) for rpg_trajectory_evaluation");
DEFINE_bool(fit_time_offset, false,
            "also find the time offset of the estimate that minimises the aligned ATE (ground truth "
            "interpolated at the shifted stamps): time_offset_s > 0 = the estimate lags (its pose stamped "
            "t is the camera at t - offset), ate_rmse_m_at_offset beside ate_rmse_m");
DEFINE_double(time_offset_range, 0.1, "--fit-time-offset searches offsets in [-this, +this] seconds");
DEFINE_double(time_offset_resolution, 1e-4, "--fit-time-offset grid step [s]");
DEFINE_string(frames, "",
              "frames.csv of the run (evtrack track): adds ate_all_rmse_m, the ATE over every recorded "
              "frame's reported pose (the held pose when lost), beside ate_rmse_m (tracked frames only)");

namespace evtrack {
namespace app {
namespace {

// "auto" -> {} ; "0.5,1,2" -> {0.5, 1, 2}.
bool ParseDistances(const std::string& text, std::vector<double>* out) {
  out->clear();
  if (text == "auto") return true;
  size_t a = 0;
  while (a <= text.size()) {
    size_t b = text.find(',', a);
    if (b == std::string::npos) b = text.size();
    const std::string item = text.substr(a, b - a);
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(d > 0) || !std::isfinite(d)) return false;
    out->push_back(d);
    a = b + 1;
  }
  return !out->empty();
}

Trajectory Crop(const Trajectory& t, int64_t t0, int64_t t1) {
  Trajectory out;
  for (const StampedPose& p : t.poses())
    if (p.t_ns >= t0 && p.t_ns <= t1) out.Append(p.t_ns, p.T_world_cam);
  return out;
}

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
  o.fit_time_offset = FLAGS_fit_time_offset;
  o.time_offset.range_s = FLAGS_time_offset_range;
  o.time_offset.resolution_s = FLAGS_time_offset_resolution;
  if (!FLAGS_fit_time_offset && (!gflags::GetCommandLineFlagInfoOrDie("time_offset_range").is_default ||
                                 !gflags::GetCommandLineFlagInfoOrDie("time_offset_resolution").is_default))
    return Fail("eval", "--time-offset-range / --time-offset-resolution need --fit-time-offset");
  std::string why;
  if (!o.Check(&why)) return Fail("eval", why);
  RpgRelativeErrorOptions rpg;
  if (!ParseDistances(FLAGS_rpe_distances, &rpg.distances_m))
    return Fail("eval", "--rpe-distances: expected auto or positive metres D1,D2,... (got '" +
                            FLAGS_rpe_distances + "')");
  rpg.max_dt_s = o.max_dt_s;
  rpg.align = o.align;
  if (!FLAGS_start_time.empty() && !ParseSecToNs(FLAGS_start_time, &rpg.start_ns))
    return Fail("eval", "--start-time: not a number of seconds: '" + FLAGS_start_time + "'");
  if (!FLAGS_end_time.empty() && !ParseSecToNs(FLAGS_end_time, &rpg.end_ns))
    return Fail("eval", "--end-time: not a number of seconds: '" + FLAGS_end_time + "'");
  if (!rpg.Check(&why)) return Fail("eval", why);
  Trajectory gt, est;
  Status s = ReadTum(FLAGS_gt, &gt);
  if (!s.ok()) return Fail("eval", s.message());
  s = ReadTum(FLAGS_est, &est);
  if (!s.ok()) return Fail("eval", s.message());
  if (!FLAGS_export_rpg.empty()) {
    s = ExportRpgResultsFolder(FLAGS_export_rpg, gt, est, o.align, rpg.start_ns, rpg.end_ns);
    if (!s.ok()) return Fail("eval", s.message());
  }
  // The window applies to the ground truth (ATE: its poses inside; RPE: rpg's rule).
  const Trajectory gt_window = Crop(gt, rpg.start_ns, rpg.end_ns);
  TrajectoryErrors e;
  s = EvaluateTrajectory(gt_window, est, o, &e);
  if (!s.ok()) return Fail("eval", FLAGS_est + " vs " + FLAGS_gt + ": " + s.message());
  // rpg's relative error has its own (unique) association: when it finds too
  // few pairs (e.g. with --assoc nearest and a wide --max-dt) it is reported
  // as missing, and the ATE still stands.
  RpgRelativeErrorResult rel;
  const Status rel_status = ComputeRpgRelativeErrors(gt, est, rpg, &rel);

  // All recorded frames (frames.csv), same options: shows drift after a loss.
  bool has_all = false;
  TrajectoryErrors e_all;
  if (!FLAGS_frames.empty()) {
    std::vector<FrameRecord> frames;
    s = ReadFramesCsv(FLAGS_frames, &frames);
    if (!s.ok()) return Fail("eval", s.message());
    TrajectoryEvalOptions o_all = o;
    o_all.fit_time_offset = false;  // fitted on the tracked frames only
    s = EvaluateTrajectory(gt, ReportedTrajectory(frames), o_all, &e_all);
    if (!s.ok()) return Fail("eval", FLAGS_frames + " vs " + FLAGS_gt + ": " + s.message());
    has_all = true;
  }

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
    if (e.has_time_offset) {
      TimeOffsetFitToJson(e.time_offset, &j);
      j["time_offset_range_s"] = o.time_offset.range_s;
      j["time_offset_resolution_s"] = o.time_offset.resolution_s;
    }
    if (has_all) {
      j["frames"] = FLAGS_frames;
      j["ate_all_rmse_m"] = e_all.ate_rmse_m;
      j["ate_all_matched_poses"] = e_all.matched_poses;
    }
    if (o.rpe_delta_m > 0) {
      j["rpe_delta_m"] = o.rpe_delta_m;
    } else {
      j["rpe_delta_s"] = o.rpe_delta_s;
    }
    j["rpe_pairs"] = e.rpe_pairs;
    // No pair at the requested delta: null, not a made-up number.
    j["rpe_trans_rmse_m"] = has_rpe ? nlohmann::json(e.rpe_trans_rmse_m) : nlohmann::json(nullptr);
    j["rpe_rot_rmse_deg"] = has_rpe ? nlohmann::json(e.rpe_rot_rmse_deg) : nlohmann::json(nullptr);
    j["gt_length_m"] = rel.gt_length_m;
    nlohmann::json list = nlohmann::json::array();
    for (const RpgRelativeError& r : rel.per_distance)
      list.push_back({{"distance_m", r.distance_m},
                      {"samples", r.trans.num_samples},
                      {"trans_rmse_m", r.trans.rmse},
                      {"trans_mean_m", r.trans.mean},
                      {"trans_median_m", r.trans.median},
                      {"trans_std_m", r.trans.std},
                      {"trans_max_m", r.trans.max},
                      {"trans_mean_percent", r.trans_perc.mean},
                      {"rot_rmse_deg", r.rot.rmse},
                      {"rot_mean_deg", r.rot.mean},
                      {"yaw_mean_deg", r.yaw.mean}});
    j["rpe"] = list;
    if (!rel_status.ok()) j["rpe_error"] = rel_status.message();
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
  if (e.has_time_offset)
    std::printf(
        "  time offset:   %+.4f s (%s)  ATE rmse %.4f m at the offset, %.4f m at 0 (%zu poses with ground "
        "truth at every offset in +-%.4g s, step %.4g s)%s\n",
        e.time_offset.time_offset_s,
        e.time_offset.time_offset_s > 0   ? "the estimate lags"
        : e.time_offset.time_offset_s < 0 ? "the estimate leads"
                                          : "none",
        e.time_offset.ate_rmse_m_at_offset, e.time_offset.ate_rmse_m_at_zero, e.time_offset.poses,
        o.time_offset.range_s, o.time_offset.resolution_s,
        e.time_offset.at_bound ? "  WARNING: at the end of the search range" : "");
  if (has_all)
    std::printf("  ATE all frames [m]: rmse %.4f over %zu recorded frames (%s, the held pose when lost)\n",
                e_all.ate_rmse_m, e_all.matched_poses, FLAGS_frames.c_str());
  const std::string delta =
      o.rpe_delta_m > 0 ? std::to_string(o.rpe_delta_m) + " m" : std::to_string(o.rpe_delta_s) + " s";
  if (has_rpe) {
    std::printf("  RPE (%s):  translation rmse %.4f m  rotation rmse %.3f deg  (%zu pairs)\n", delta.c_str(),
                e.rpe_trans_rmse_m, e.rpe_rot_rmse_deg, e.rpe_pairs);
  } else {
    std::printf("  RPE (%s):  no pose pair this far apart\n", delta.c_str());
  }
  if (!rel_status.ok())
    std::printf("  relative error (rpg_trajectory_evaluation): %s\n", rel_status.message().c_str());
  if (rel_status.ok())
    std::printf("  relative error (rpg_trajectory_evaluation), ground truth %.3f m:\n", rel.gt_length_m);
  for (const RpgRelativeError& r : rel.per_distance)
    std::printf(
        "    %8.2f m: %5zu samples  trans rmse %.4f m  mean %.4f m  median %.4f m  (%.2f %%)  rot rmse %.3f "
        "deg\n",
        r.distance_m, r.trans.num_samples, r.trans.rmse, r.trans.mean, r.trans.median, r.trans_perc.mean,
        r.rot.rmse);
  if (!FLAGS_export_rpg.empty()) std::printf("  rpg results folder: %s\n", FLAGS_export_rpg.c_str());
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kEval,
    {"eval",
     "ATE / RPE of an estimated trajectory against ground truth",
     "evtrack eval --gt GT.txt --est EST.txt [--align se3|sim3|posyaw|none] "
     "[--max-dt 0.02]\n    [--assoc unique|nearest] [--rpe-delta S | --rpe-delta-m D] "
     "[--rpe-distances auto|D1,D2,...]\n    [--start-time S] [--end-time S] [--export-rpg DIR]\n    "
     "[--frames frames.csv] [--json]\n\n"
     "Associates stamps (rpg_trajectory_evaluation's or evo's rule), aligns all matched\n"
     "poses (Umeyama), prints ATE (translation RMSE/mean/median/max, rotation RMSE) and\n"
     "RPE. Refuses fewer than 3 matched poses and unsorted stamps.\n"
     "Also rpg_trajectory_evaluation's relative error at sub-trajectory lengths, computed as\n"
     "that tool does (unique association, sim3 scale applied, no per-segment alignment);\n"
     "--start-time/--end-time: absolute stamps [s], inclusive, on the ground truth (rpg's\n"
     "start_end_time.yaml). --export-rpg DIR writes the folder rpg's scripts read.\n"
     "With --frames, also the ATE over every recorded frame of the run (ate_all_rmse_m).\n"
     "--fit-time-offset: the shift d of the estimate's stamps minimising the aligned ATE, on a grid\n"
     "(default +-0.1 s at 0.1 ms), ground truth interpolated at t - d; time_offset_s > 0 means the\n"
     "estimate lags (its pose stamped t is the camera at t - d); ate_rmse_m_at_offset is the ATE there\n"
     "(over the poses that have ground truth at every offset of the range).",
     {"gt", "est", "align", "max_dt", "assoc", "rpe_delta", "rpe_delta_m", "rpe_distances", "start_time",
      "end_time", "export_rpg", "frames", "fit_time_offset", "time_offset_range", "time_offset_resolution"},
     &RunEval});

}  // namespace app
}  // namespace evtrack
