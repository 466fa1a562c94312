#pragma once
// Frame: one tick of the odometry (solvers/vo/odometry.h), everything it built
// and decided. Poses are of the RECTIFIED left camera (T_world_cam); the
// FrameRecord's T_world_cam is the raw left camera (what files hold).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry.h"
#include "costs/alignment_cost.h"
#include "representations/tracking_image.h"
#include "solvers/frame_record.h"
#include "solvers/representation_policy.h"

namespace evtrack {

struct Frame {
  int64_t t_ns = 0;      // tick time (the pose's stamp is image->t_ns())
  int64_t index = 0;     // tick index k >= 1 (the point-sampling seed stream)
  SE3 T_world_cam_init;  // prediction of the motion model
  SE3 T_world_cam;       // estimate if tracked, else the held pose
  bool tracked = false;
  RepresentationKind kind = RepresentationKind::kTs;
  std::shared_ptr<const TrackingImage> ts, em;  // images built for the frame (null if not built)
  // The image the frame was tracked on (ts or em).
  const TrackingImage* image() const { return kind == RepresentationKind::kEm ? em.get() : ts.get(); }
  // Sampled map points in the map's reference frame, and the initial
  // T_cur_ref = T_world_cam_init^-1 * map.T_world_ref.
  std::vector<Eigen::Vector3d> points_ref;
  SE3 T_cur_ref_init;
  // tracker.solver lean: its first linearisation on `ts` at T_cur_ref_init,
  // computed once for the degeneracy check and the solve (Tracker::Linearize).
  std::shared_ptr<const AlignmentNormalEquations> ts_linearization;
  FrameRecord record;
};

}  // namespace evtrack
