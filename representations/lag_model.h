#pragma once
// The expected lag of the time surface's blurred negative ridge behind a
// moving edge (the analysis in docs/lag.md; checked against the real
// TimeSurface in tests/representations/lag_model_test.cc).
//
// Model: a straight edge moving at normal speed v [px/s]; a pixel the edge
// crossed (tau = decay_s) ago holds 255 exp(-tau'/tau), i.e. behind the edge
// the positive TS is the one-sided exponential exp(u / L), u <= 0 the signed
// distance to the edge, L = v tau [px], and 0 ahead of it. Blurred by a
// Gaussian of sigma [px] it becomes exp(u/L) Phi(-(u + sigma^2/L) / sigma)
// (up to a constant), whose maximum (the negative image's minimum, where the
// tracker puts the edge) lies at u* = -sigma (a + r), r = sigma / L, a the
// root of phi(a) / Phi(a) = r (the inverse Mills ratio). The tracker then
// sees the edge where it was
//     lag = -u* / v = (sigma / v) (a + r)      seconds ago,
// which tends to tau for slow edges (L << sigma: the ridge is the blurred
// exponential's mean) and to 0 like (sigma / v) sqrt(2 ln(L / (sigma sqrt(2 pi))))
// for fast ones. Pixel sampling and the bicubic read add less than a pixel
// (the test bounds it).
//
// The event map of the latest N events spans a window W of event time. With
// profile flat its pixels are set to 255 whatever their age, so the blurred
// band is symmetric and its centre lags the newest edge by W / 2 (EventMap's
// window middle); a band wider than the blur is flat inside (no unique
// minimum). With profile age_ramp a pixel holds (t_e - t_0) / (t_newest -
// t_0): along the edge's normal the ramp I(u) = 1 + u / L on [-L, 0]
// (L = v R, R = t_newest - t_0 the ramp's length), whose blurred maximum
// solves Phi((u + L) / sigma) - Phi(u / sigma) = (L / sigma) phi(u / sigma):
// R / 3 behind the newest edge for narrow bands (L << sigma: the ramp's
// weighted mean), about sigma sqrt(2 ln(L / (sigma sqrt(2 pi)))) px for wide
// ones (1.7 px at L = 10 sigma, 2.4 px at 40 sigma): one minimum, near the
// edge (EventMapRampLagS).

#include <string>
#include <vector>

namespace evtrack {

// How the tracker removes a representation's lag (option
// representations.{ts,em}.lag_compensation; solvers/vo/lag_compensation.h):
//   none        align the map with the image as it is (the pose lags);
//   predict     solve as with none, then predict the pose from the image's
//               effective time t - lag (lag: the median over the frame's
//               points) to the frame time t with the tracked velocity; the
//               tracker's own loop (prediction, history) keeps the solved
//               poses, so the compensation feeds nothing back;
//   warp        move the map points by the camera's motion over that median
//               lag before the solve (the pose solved is the camera at t);
//   warp_point  the same with each point's own lag;
//   offset_free (time surface only) the representation itself: ESVO2's
//               offset-free time surface ("OS-TS", Niu et al., T-RO 2025):
//               the tracking image keeps the unblurred TS wherever a pixel
//               holds an event (positive value >= kOffsetFreeMinValue, the
//               8-bit TS's nonzero pixels) and takes the blurred TS only at
//               the empty pixels, so the blur widens the basin ahead of an
//               edge without moving its minimum back along the trail: the
//               minimum stays at the newest events (docs/lag.md). The
//               tracker changes nothing (no motion model needed);
//   offset_free_predict  the offset-free image, and predict with its own
//               lag: the newest pixel that fired at an edge is, at a uniform
//               phase of the edge within it, half a pixel of normal motion
//               behind the edge (OffsetFreeLagS).
//   predict_age as predict, but the lag is not modelled: it is read off the
//               image's own clock after the solve: the time since the edge
//               that fired the newest event near each point was where the
//               solved pose puts the point (the time surface's
//               NewestEventNear, extrapolated with the point's image motion;
//               with a map placed at its events' poses, gt_map.pose_at:
//               event, the solved pose is the camera at that time), the
//               weighted median over the points, weight = the squared image
//               speed along the edge normal (solvers/vo/lag_compensation.h
//               MeasureLag); any representation (the EM reads the time
//               surface's clock);
//   offset_free_predict_age  the offset-free image, and predict_age.
enum class LagCompensation {
  kNone,
  kPredict,
  kWarp,
  kWarpPoint,
  kOffsetFree,
  kOffsetFreePredict,
  kPredictAge,
  kOffsetFreePredictAge
};
bool ParseLagCompensation(const std::string& name, LagCompensation* out);
// The names ParseLagCompensation accepts, for error messages: "none, predict,
// warp, ... or offset_free_predict_age".
std::string LagCompensationNames();
// True for the modes the tracker applies (predict, warp, warp_point,
// offset_free_predict and the *_age modes: they need the tracked velocity);
// false for none and for offset_free, which is a change of the image only.
bool LagCompensationInTracker(LagCompensation mode);
// predict, offset_free_predict and the *_age modes: the solved pose is
// predicted to the frame time.
bool LagCompensationPredicts(LagCompensation mode);
// predict_age and offset_free_predict_age: the lag is measured after the
// solve from the events' ages (solvers/vo/lag_compensation.h MeasureLag),
// not modelled before it.
bool LagCompensationMeasuresAge(LagCompensation mode);
// offset_free, offset_free_predict and offset_free_predict_age: the time
// surface's image is offset-free.
bool LagCompensationOffsetFree(LagCompensation mode);

// The lag [s] of the offset-free TS minimum behind an edge of normal speed
// |normal_speed_px_s|: the newest pixel the edge crossed is half a pixel
// behind it on average, 0.5 / |v|; at most decay_s (also for v = 0).
double OffsetFreeLagS(double normal_speed_px_s, double decay_s);

// offset_free: a pixel whose positive TS is below this holds no event (the
// value ESVO2's 8-bit TS rounds to 0: older than ln(510) ~ 6.2 decays).
constexpr float kOffsetFreeMinValue = 0.5f;
// The age of that value in decays, ln(255 / kOffsetFreeMinValue) ~ 6.23.
constexpr double kOffsetFreeMaxAgeDecays = 6.2344107257183712;

// The root a of phi(a) / Phi(a) = r for r > 0 (phi, Phi: the standard normal
// density and distribution). Monotone decreasing in r.
double InverseMillsRatioRoot(double r);

// The lag [s] of the negative, blurred TS minimum behind an edge of normal
// speed |normal_speed_px_s| (0: decay_s, the limit), for decay_s > 0 and
// blur_sigma_px >= 0 (0: no blur, lag 0 for any v > 0).
double TimeSurfaceLagS(double normal_speed_px_s, double decay_s, double blur_sigma_px);

// The lag [s] of the blurred age-ramped event map's minimum behind its
// newest edge (above): edge normal speed |normal_speed_px_s|, ramp length
// ramp_s [s] (>= 0), blur sigma [px] (>= 0). ramp_s / 3 at v = 0, 0 without
// blur or ramp.
// floor f in [0, 1): the ramp f + (1 - f)(1 + u / L) (EventMapOptions::ramp_floor).
double EventMapRampLagS(double normal_speed_px_s, double ramp_s, double blur_sigma_px, double floor = 0.0);

// TimeSurfaceLagS tabulated once for one decay and blur: kSize speeds
// log-spaced over [kMinSpeed, kMaxSpeed] px/s, linear in log(speed) between
// them (relative error < 5e-4, LagModel test); the exact function outside.
// What the tracker calls per map point (the bisection costs ~5 us).
class TimeSurfaceLagTable {
 public:
  static constexpr int kSize = 512;
  static constexpr double kMinSpeed = 0.1, kMaxSpeed = 1e5;
  TimeSurfaceLagTable(double decay_s, double blur_sigma_px);
  double LagS(double normal_speed_px_s) const;

 private:
  double decay_s_, sigma_px_;
  std::vector<double> lag_s_;
};

// The standard deviation [px] of the discrete Gaussian the tracking images
// are blurred with (image_ops.h's GaussianKernel taps): 1.0 for the default
// 5-tap binomial 1 4 6 4 1; 0 for kernel_size 1.
double BlurKernelSigmaPx(int kernel_size, double sigma);

}  // namespace evtrack
