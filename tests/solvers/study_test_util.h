#pragma once
// Helpers for the sweep tests: a fake `evtrack track` (a shell script with
// the same CLI contract) and a ground-truth trajectory.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {
namespace study_test {

// A fresh folder under the gtest temp dir.
inline std::string FreshDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/evtrack_study_" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// 2 s at 100 Hz of smooth 6-DoF motion.
inline Trajectory GroundTruth() {
  Trajectory t;
  for (int i = 0; i <= 200; ++i) {
    const double s = 0.01 * i;
    t.Append(SecToNs(100.0 + s), SE3(ExpSO3(Eigen::Vector3d(0.1 * std::sin(s), 0.2 * s, 0.05 * s)),
                                     Eigen::Vector3d(std::sin(s), 0.3 * s, 0.1 * std::cos(s))));
  }
  return t;
}

// The fake tracker: --sequence is a TUM file it copies with x jittered by
// +-(noise * seed) metres, alternating per pose (so no alignment removes
// it), noise read from the effective config key `noise:` or, if absent, as
// lambda_threshold / 1000; a config with `lost_every: K` marks every K-th
// frame lost; `lag_s: L` delays the trajectory's stamps by L seconds (each
// pose then describes the camera L earlier); `exit_code: C` makes it fail. Each call appends a line to
// $FAKE_TRACK_CALLS. With --snapshot-at it writes a 1x1 PNG.
inline std::string WriteFakeTracker(const std::string& dir) {
  const std::string path = dir + "/fake_track.sh";
  std::ofstream f(path);
  f << R"SH(#!/bin/sh
set -e
cfg=""; seed=0; out=""; seq=""; snap=""
while [ $# -gt 0 ]; do
  case "$1" in
    --config) cfg="$2"; shift ;;
    --seed) seed="$2"; shift ;;
    --out) out="$2"; shift ;;
    --sequence) seq="$2"; shift ;;
    --snapshot-at) snap="$2"; shift ;;
    --duration|--start|--end|--dataset|--sequence-seed) shift ;;
    *) echo "fake_track: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$FAKE_TRACK_CALLS" ] && echo "$out" >> "$FAKE_TRACK_CALLS"
code=$(awk '/^exit_code:/ {print $2}' "$cfg")
if [ -n "$code" ]; then echo "fake_track: failing on purpose" >&2; exit "$code"; fi
noise=$(awk '/^noise:/ {print $2}' "$cfg")
if [ -z "$noise" ]; then noise=$(awk '/lambda_threshold:/ {print $2 / 1000.0}' "$cfg"); fi
lost=$(awk '/^lost_every:/ {print $2}' "$cfg")
[ -z "$lost" ] && lost=0
mkdir -p "$out"
lag=$(awk '/^lag_s:/ {print $2}' "$cfg")
if [ -z "$lag" ]; then
awk -v n="$noise" -v s="$seed" '!/^#/ && NF == 8 { k++; d = (k % 2 ? 1 : -1) * n * s;
  printf "%s %.9f %s %s %s %s %s %s\n", $1, $2 + d, $3, $4, $5, $6, $7, $8 }' "$seq" > "$out/trajectory.txt"
else
awk -v n="$noise" -v s="$seed" -v g="$lag" '!/^#/ && NF == 8 { k++; d = (k % 2 ? 1 : -1) * n * s;
  printf "%.9f %.9f %s %s %s %s %s %s\n", $1 + g, $2 + d, $3, $4, $5, $6, $7, $8 }' "$seq" > "$out/trajectory.txt"
fi
echo "t,representation,lambda_mode,lambda,lambda_canonical,lambda_esvo,iterations,cost_initial,cost_final,points_map,points_sampled,points_valid,points_inlier,ts_build_ms,em_build_ms,degeneracy_ms,solve_ms,map_updated,map_ms,termination,lost,lost_reason,stamp,tx,ty,tz,qx,qy,qz,qw" > "$out/frames.csv"
awk -v L="$lost" '!/^#/ && NF == 8 { k++; l = (L > 0 && k % L == 0) ? 1 : 0; rep = (k % 4 == 0) ? "em" : "ts";
  printf "%s,%s,esvo,%d,1,%d,3,10,5,100,90,80,70,%s,%s,0.5,2,0,0,CONVERGENCE,%d,,%s,%s,%s,%s,%s,%s,%s,%s\n", $1, rep,
  20 + (k % 40), 20 + (k % 40), (rep == "ts" ? "4" : "0"), (rep == "em" ? "0.25" : "0"), l, $1, $2, $3, $4, $5, $6,
  $7, $8 }' "$seq" >> "$out/frames.csv"
frames=$(($(wc -l < "$out/frames.csv") - 1))
lostn=$(awk -F, 'NR > 1 && $21 == 1 {n++} END {print n + 0}' "$out/frames.csv")
echo "{\"map_source\": \"gt\", \"reinit\": \"gt\", \"frames\": $frames, \"tracked_frames\": $((frames - lostn)), \"lost_frames\": $lostn, \"em_frames\": 0, \"map_updates\": 1, \"map_updates_kept\": 0, \"events_left\": 0, \"events_right\": 0, \"tracker_ms_mean\": 2.0, \"iterations_mean\": 3, \"ts_build_ms_mean\": 0, \"em_build_ms_mean\": 0, \"degeneracy_ms_mean\": 0, \"map_ms_mean\": 0, \"frame_ms_mean\": 2.0, \"processed_s\": 1.0, \"wall_s\": 0.4, \"realtime_factor\": 2.5, \"seed\": $seed}" > "$out/run.json"
if [ -n "$snap" ]; then printf '\211\120\116\107\015\012\032\012\000\000\000\015\111\110\104\122\000\000\000\001\000\000\000\001\010\006\000\000\000\037\025\304\211\000\000\000\012\111\104\101\124\170\234\143\000\001\000\000\005\000\001\015\012\055\264\000\000\000\000\111\105\116\104\256\102\140\202' > "$out/snapshot_ts_$snap.png"; fi
exit 0
)SH";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline int CountLines(const std::string& path) {
  std::ifstream f(path);
  std::string l;
  int n = 0;
  while (std::getline(f, l)) ++n;
  return n;
}

}  // namespace study_test
}  // namespace evtrack
