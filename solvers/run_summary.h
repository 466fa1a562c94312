#pragma once
// RunSummary: the figures of one `evtrack track` run, the schema of the
// "summary" part of run.json. ONE definition shared by the writer
// (apps/cmd_track.cc) and the readers (sweep tables, tests): ToJson writes
// every field, FromJson requires every field, and a missing or mistyped key
// is an error naming it, never a silent 0.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "core/status.h"

namespace evtrack {

struct RunSummary {
  std::string map_source;  // gt | stereo | ...
  std::string reinit;      // gt | map
  int64_t frames = 0;      // recorded frames (rows of frames.csv)
  int64_t tracked_frames = 0;
  int64_t lost_frames = 0;
  int64_t em_frames = 0;
  int64_t map_updates = 0;
  int64_t map_updates_kept = 0;
  int64_t events_left = 0;
  int64_t events_right = 0;
  double tracker_ms_mean = 0, iterations_mean = 0;
  double ts_build_ms_mean = 0, em_build_ms_mean = 0, degeneracy_ms_mean = 0, map_ms_mean = 0;
  double frame_ms_mean = 0;
  double processed_s = 0, wall_s = 0, realtime_factor = 0;

  template <class Self, class V>
  static void Fields(Self& s, V&& v) {
    v("map_source", s.map_source);
    v("reinit", s.reinit);
    v("frames", s.frames);
    v("tracked_frames", s.tracked_frames);
    v("lost_frames", s.lost_frames);
    v("em_frames", s.em_frames);
    v("map_updates", s.map_updates);
    v("map_updates_kept", s.map_updates_kept);
    v("events_left", s.events_left);
    v("events_right", s.events_right);
    v("tracker_ms_mean", s.tracker_ms_mean);
    v("iterations_mean", s.iterations_mean);
    v("ts_build_ms_mean", s.ts_build_ms_mean);
    v("em_build_ms_mean", s.em_build_ms_mean);
    v("degeneracy_ms_mean", s.degeneracy_ms_mean);
    v("map_ms_mean", s.map_ms_mean);
    v("frame_ms_mean", s.frame_ms_mean);
    v("processed_s", s.processed_s);
    v("wall_s", s.wall_s);
    v("realtime_factor", s.realtime_factor);
  }
  // Adds every field to *j (an object).
  void ToJson(nlohmann::json* j) const;
  // `where` names the file in errors ("run.json: key 'lost_frames' is missing").
  static Status FromJson(const nlohmann::json& j, const std::string& where, RunSummary* out);
};

}  // namespace evtrack
