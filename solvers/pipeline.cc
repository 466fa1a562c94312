#include "solvers/pipeline.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>

#include "core/progress.h"
#include "core/time.h"

namespace evtrack {

Status RunOfflinePipeline(const Sequence& seq, const TrackerConfig& config, const RunOptions& options,
                          PipelineResult* result) {
  *result = PipelineResult();
  if (!options.snapshot_at_s.empty() && !options.on_snapshot)
    return Status::Error("snapshots requested without a snapshot writer");
  const int64_t t_begin = seq.t_begin_ns();
  OdometryOptions oo;
  oo.seed = options.seed;
  oo.map_source = options.map_source;
  oo.reinit = options.reinit;
  oo.t_start_ns = t_begin + (options.start_s > 0 ? SecToNs(options.start_s) : 0);
  oo.t_stop_ns = options.end_s > 0 ? t_begin + SecToNs(options.end_s) : -1;
  oo.always_build_em = !options.snapshot_at_s.empty();
  oo.event_chunk_s = options.event_chunk_s;
  std::unique_ptr<Odometry> odo;
  try {
    odo = std::make_unique<Odometry>(seq, config, oo);
  } catch (const Error& e) {
    return Status::Error(e.what());
  }
  result->map_source = odo->map_source_name();
  result->reinit = ReinitModeName(odo->reinit());
  result->effective_config = odo->EffectiveConfig();
  EVTRACK_RETURN_IF_ERROR(odo->Open());

  std::vector<double> snaps = options.snapshot_at_s;
  std::sort(snaps.begin(), snaps.end());
  size_t next_snap = 0;
  const int64_t span = odo->t_stop_ns() - odo->t_start_ns();
  const auto wall0 = std::chrono::steady_clock::now();
  ProgressBar bar("tracking " + seq.name(), 1000, options.progress);
  int64_t t_last = odo->t_start_ns();
  for (;;) {
    int64_t t;
    bool have;
    EVTRACK_RETURN_IF_ERROR(odo->NextTick(&t, &have));
    if (!have) break;
    const Frame* f = nullptr;
    EVTRACK_RETURN_IF_ERROR(odo->Tick(t, &f));
    t_last = t;
    bar.Update(span > 0 ? (t - odo->t_start_ns()) * 1000 / span : 1000);
    // Snapshots are taken on solved frames (a frame waiting for a map built no image).
    while (f && f->ts && next_snap < snaps.size() && t >= t_begin + SecToNs(snaps[next_snap])) {
      SnapshotData sd;
      sd.at_s = snaps[next_snap];
      sd.t_ns = t;
      sd.T_world_cam = f->T_world_cam;
      sd.map = odo->map();
      sd.ts = f->ts;
      sd.em = f->em ? f->em : odo->em()->Build(t);
      sd.cam = &odo->camera();
      EVTRACK_RETURN_IF_ERROR(options.on_snapshot(sd));
      ++next_snap;
    }
  }
  bar.Finish();
  for (; next_snap < snaps.size(); ++next_snap)
    LOG(WARNING) << "snapshot at " << snaps[next_snap] << " s not taken: outside the tracked range";
  odo->Finish();
  result->odometry = odo->result();
  result->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result->processed_s = NsToSec(t_last - odo->t_start_ns());
  result->realtime_factor = result->wall_s > 0 ? result->processed_s / result->wall_s : 0.0;
  return Status::Ok();
}

}  // namespace evtrack
