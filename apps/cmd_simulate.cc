// evtrack simulate --sequence NAME --out DIR [--duration S] [--seed N] [--json]
#include <dirent.h>
#include <sys/stat.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/io/builtin.h"
#include "core/io/evtrack_format.h"

namespace evtrack {
namespace app {
namespace {

bool FlagIsDefault(const char* name) {
  gflags::CommandLineFlagInfo info;
  return !gflags::GetCommandLineFlagInfo(name, &info) || info.is_default;
}

nlohmann::json CountsJson(const EventCounts& c) {
  return {{"total", c.total}, {"positive", c.positive}, {"negative", c.negative}};
}

int RunSimulate(const std::vector<std::string>& args) {
  if (!args.empty())
    return Fail("simulate", "unexpected argument '" + args[0] + "' (see evtrack simulate --help)");
  std::string names;
  for (const std::string& n : BuiltinSequenceNames()) names += (names.empty() ? "" : ", ") + n;
  if (FLAGS_sequence.empty()) return Fail("simulate", "missing --sequence NAME (one of: " + names + ")");
  sim::SimulationSpec spec;
  Status s = BuiltinSequenceSpec(FLAGS_sequence, &spec);
  if (!s.ok()) return Fail("simulate", s.message());
  if (FLAGS_out.empty()) return Fail("simulate", "missing --out DIR");
  if (!FlagIsDefault("duration") && !(FLAGS_duration > 0))
    return Fail("simulate", "--duration must be > 0 seconds, got " + std::to_string(FLAGS_duration));
  if (!FlagIsDefault("seed") && FLAGS_seed < 0)
    return Fail("simulate", "--seed must be >= 0, got " + std::to_string(FLAGS_seed));
  sim::SimulatorOptions o;
  s = BuiltinSimulatorOptions(FLAGS_sequence, FLAGS_duration, FLAGS_seed, &o);
  if (!s.ok()) return Fail("simulate", s.message());
  spec.hover = sim::HoverTimingForDuration(o.duration_s);
  if (!SafeToWriteSequenceFolder(FLAGS_out))
    return Fail("simulate",
                FLAGS_out + ": exists and is neither empty nor a sequence folder; refusing to write into it");
  s = MakeDirs(FLAGS_out);
  if (!s.ok()) return Fail("simulate", s.message());
  sim::SimulationSummary sum;
  s = sim::SimulateToFolder(FLAGS_sequence, spec, o, FLAGS_out, &sum);
  if (!s.ok()) return Fail("simulate", s.message());
  const double rate_l = sum.left.total / sum.duration_s, rate_r = sum.right.total / sum.duration_s;
  if (FLAGS_json) {
    nlohmann::json j;
    j["sequence"] = FLAGS_sequence;
    j["out"] = FLAGS_out;
    j["duration_s"] = sum.duration_s;
    j["seed"] = o.seed;
    j["width"] = o.width;
    j["height"] = o.height;
    j["events"] = {{"left", CountsJson(sum.left)},
                   {"right", CountsJson(sum.right)},
                   {"total", sum.left.total + sum.right.total}};
    j["event_rate_per_s"] = {{"left", rate_l}, {"right", rate_r}};
    j["noise_events"] = {{"left", sum.noise_left}, {"right", sum.noise_right}};
    j["groundtruth_poses"] = static_cast<uint64_t>(sum.duration_s * o.gt_rate_hz + 1.5);
    j["depth_frames"] = sum.depth_frames;
    j["render_steps"] = sum.steps;
    j["mean_speed_mps"] = sum.mean_speed_mps;
    j["max_rotation_deg"] = sum.max_rotation_deg;
    j["wall_time_s"] = sum.wall_time_s;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("%s -> %s\n", FLAGS_sequence.c_str(), FLAGS_out.c_str());
  std::printf("  duration:     %.3f s, seed %llu, %dx%d stereo, f = %g px, baseline %.3f m\n", sum.duration_s,
              static_cast<unsigned long long>(o.seed), o.width, o.height, o.focal_px, o.baseline_m);
  std::printf("  events left:  %llu (%.0f ev/s; %llu positive, %llu noise)\n",
              static_cast<unsigned long long>(sum.left.total), rate_l,
              static_cast<unsigned long long>(sum.left.positive),
              static_cast<unsigned long long>(sum.noise_left));
  std::printf("  events right: %llu (%.0f ev/s; %llu positive, %llu noise)\n",
              static_cast<unsigned long long>(sum.right.total), rate_r,
              static_cast<unsigned long long>(sum.right.positive),
              static_cast<unsigned long long>(sum.noise_right));
  std::printf("  motion:       mean speed %.2f m/s, max rotation %.1f deg; %llu render steps\n",
              sum.mean_speed_mps, sum.max_rotation_deg, static_cast<unsigned long long>(sum.steps));
  std::printf("  depth:        %llu frames at %g Hz; ground truth at %g Hz\n",
              static_cast<unsigned long long>(sum.depth_frames), o.depth_rate_hz, o.gt_rate_hz);
  std::printf("  generated in  %.1f s\n", sum.wall_time_s);
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(kSimulate,
                         {"simulate",
                          "writes a built-in synthetic stereo sequence",
                          "evtrack simulate --sequence NAME --out DIR [--duration S] [--seed N] [--json]\n\n"
                          "NAME: simu_office_planar, simu_poster_planar, simu_checkerboard_planar,\n"
                          "simu_office_6dof, simu_poster_6dof, simu_checkerboard_6dof, simu_office_hover,\n"
                          "simu_boxes_6dof. Default 10 s, seed 1. DIR receives the project's sequence\n"
                          "format (sequence.yaml, calib.yaml, events/{left,right}.h5, groundtruth.txt,\n"
                          "depth/left.h5). A progress bar is drawn on a terminal; a summary is printed\n"
                          "at the end (--json: one object).",
                          {"sequence", "out", "duration", "seed"},
                          &RunSimulate});

}  // namespace app
}  // namespace evtrack
