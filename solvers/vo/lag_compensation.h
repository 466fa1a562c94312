#pragma once
// Lag compensation: the tracking images show the scene some time before
// they are built (the TS's blurred ridge trails a moving edge, the EM's band
// is centred on its window's middle; representations/lag_model.h), so the
// pose aligning the map with them as they are is the camera in the past.
// The options (LagCompensation, representations.{ts,em}.lag_compensation)
// keep the poses on the tracking grid and set no constant by hand:
//
//   X = T_cur_ref p_ref                 the point in the predicted camera at t
//   xi = [rho; phi]                     body twist per second, the camera at
//                                       t - d being T_world_cam(t) Exp(-d xi)
//   X' = X + d (phi x X + rho)          the point in the camera at t - d
//                                       (first order: d |phi| << 1)
// d per point: the representation's ExpectedLagS at the point's image speed
// along the edge normal (the gradient of the tracking image at its predicted
// projection; the whole image speed where the gradient vanishes).
//   warp_point  p_ref' = T_ref_cur X' with each point's d;
//   warp        the same with the median d of the frame's points;
//   predict     nothing moves; the odometry solves as without compensation
//               and reports T_world_cam(t) = T_solved Exp(d_median xi)
//               (offset_free_predict: the same, with the offset-free TS's
//               ExpectedLagS; the median over a subsample, kLagMedianPoints).
//   predict_age, offset_free_predict_age  the same prediction, with the lag
//               measured after the solve (MeasureLag): the age of the latest
//               events where the solved pose puts the points.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "representations/lag_model.h"
#include "representations/representation.h"
#include "representations/tracking_image.h"
#include "solvers/vo/motion_model.h"

namespace evtrack {

struct LagCompensationResult {
  int points_moved = 0;     // points given a lag (moved by warp / warp_point)
  double lag_median_s = 0;  // their median lag
};

// predict / offset_free_predict take the median lag over every k-th point
// only, k = max(1, points / kLagMedianPoints): the lag of a point costs a
// projection and a bicubic sample, ~0.2 ms a frame over all 2000 points
// (README "Lag"), and the median of ~250 lags estimates that of 2000.
constexpr size_t kLagMedianPoints = 250;

// The body twist per second from the camera at t (T_world_cam_t) and at
// t - h (T_world_cam_earlier): the secant, T_earlier = T_t Exp(-h xi).
Vector6d LagTwistPerSecond(const SE3& T_world_cam_t, const SE3& T_world_cam_earlier, double h_s);

// The secant twist between the newest and the oldest tracked pose of the
// history (up to PoseHistory::kCapacity frames: 70 ms at 100 Hz); zero with
// fewer than two (after a restart). Not from the prediction at t and not one
// tick apart: the compensated poses feed this velocity back, and with a
// baseline b the loop gain is lag / b; one tick (b = 10 ms) and the
// prediction made it oscillate (measured); b = 70 ms keeps it stable for
// lags up to ~35 ms (e_k = g (e_{k-1} - e_{k-8}), g = lag / b).
// Below kLagTwistMinBaselineNs of history (the first frames after a restart)
// it is zero: no compensation until the loop gain is small.
constexpr int64_t kLagTwistMinBaselineNs = 50'000'000;  // 50 ms
Vector6d LagTwistFromHistory(const PoseHistory& history);

// The lags of *points_ref (reference frame of T_cur_ref) and, for warp /
// warp_point, the points moved by them. Nothing for the *_age modes
// (MeasureLag, after the solve).
// `image` is the representation's last built image (the normal direction);
// `representation` gives ExpectedLagS. Points behind the camera or
// projecting outside the image are left as they are.
LagCompensationResult CompensateLag(LagCompensation mode, const Representation& representation,
                                    const TrackingImage& image, const PinholeCamera& cam,
                                    const SE3& T_cur_ref, const Vector6d& xi_per_s,
                                    std::vector<Eigen::Vector3d>* points_ref);

// predict_age / offset_free_predict_age: the lag of the solved pose read off
// the image's own clock. Each of the subsampled points (every k-th,
// k = max(1, points / kLagMedianPoints)) is projected with the SOLVED
// T_cur_ref to (u, v); `clock` (the time surface) gives the newest event
// near it, at pixel n, a ago (Representation::NewestEventNear); the edge
// that fired there moves by flow = d(u, v)/d(lag) (the camera's twist
// xi_per_s: pixels per second of lag, backwards in time), so it was at (u, v)
//     lag = a + ((u, v) - n) . flow / |flow|^2
// ago (< 0 if it has not got there yet). With the map placed at its events'
// poses (gt_map.pose_at: event) the pose that puts the point at (u, v) is the
// camera at that time. Each point weighs the square of its image speed along
// the edge normal (`image`'s gradient): the pixels a time shift moves it by,
// so a point on an edge parallel to the motion, whose age says nothing about
// the pose's time, weighs nothing. lag_median_s is the weighted median
// (WeightedMedian); points_moved the points with an age.
LagCompensationResult MeasureLag(const Representation& clock, const TrackingImage& image,
                                 const PinholeCamera& cam, const SE3& T_cur_ref, const Vector6d& xi_per_s,
                                 const std::vector<Eigen::Vector3d>& points_ref, int64_t t_ns);

// The weighted median of values (weights >= 0, not all 0): the smallest value
// whose cumulative weight reaches half the total (sorts a copy). 0 if empty.
double WeightedMedian(const std::vector<double>& values, const std::vector<double>& weights);

}  // namespace evtrack
