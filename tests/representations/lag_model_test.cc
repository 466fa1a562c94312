// The lag model (representations/lag_model.h) against the real TimeSurface
// and EventMap on a synthetic edge moving at a known speed.
#include "representations/lag_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/time.h"
#include "representations/event_map.h"
#include "representations/time_surface.h"
#include "test_util.h"

namespace evtrack {
namespace {

constexpr int kW = 420, kH = 24;

// A vertical edge at x = v t crossing pixel column c at t = c / v: every row
// of column c fires then (from column 0 at t = 0 on).
EventStream MovingEdge(double v_px_s, int columns) {
  EventStream s;
  for (int c = 0; c < columns; ++c) {
    const int64_t t = static_cast<int64_t>(std::llround(c / v_px_s * 1e9));
    for (int y = 0; y < kH; ++y) s.Append(static_cast<uint16_t>(c), static_cast<uint16_t>(y), t, 1);
  }
  return s;
}

// Column of the minimum of the negative image along the middle row, on the
// program's bicubic sampler, searched over [x0, x1] at 0.002 px.
double MinimumColumn(const TrackingImage& img, double x0, double x1) {
  double best = 1e30, best_x = x0;
  for (double x = x0; x <= x1; x += 0.002) {
    double v;
    img.Sample(x, kH / 2, &v, nullptr, nullptr);
    if (v < best) {
      best = v;
      best_x = x;
    }
  }
  return best_x;
}

// The TS minimum behind the edge [px] (x_e - x_min) over 25 sub-pixel phases
// of the edge around column 330: mean, smallest and largest.
struct TsMinimumOffset {
  double mean_px = 0, min_px = 1e30, max_px = -1e30;
};
// Feeds *ts the edge moving at v_px_s up to each of 25 sub-pixel phases of
// the edge around column 330 in turn and calls f(x_e, t) there.
template <class F>
void ForEachEdgePhase(TimeSurface* ts, double v_px_s, F f) {
  const EventStream s = MovingEdge(v_px_s, 340);
  size_t fed = 0;
  for (int k = 0; k < 25; ++k) {
    const double x_e = 330.0 + k / 25.0;
    const int64_t t = static_cast<int64_t>(std::llround(x_e / v_px_s * 1e9));
    const size_t upto = s.UpperBound(t);
    if (upto > fed) ts->AddEvents(s.SliceIndex(fed, upto));
    fed = upto;
    f(x_e, t);
  }
}

TsMinimumOffset MeasuredTsMinimumOffset(double v_px_s, const TimeSurfaceOptions& o) {
  const StereoRig rig = test::SmallRig(kW, kH);
  TimeSurface ts(rig, CameraSide::kLeft, o);
  TsMinimumOffset out;
  int n = 0;
  ForEachEdgePhase(&ts, v_px_s, [&](double x_e, int64_t t) {
    const auto img = ts.Build(t);
    const double L = v_px_s * o.decay_s;
    const double d = x_e - MinimumColumn(*img, std::max(2.0, x_e - 3 * L - 6), x_e + 4);
    out.mean_px += d;
    out.min_px = std::min(out.min_px, d);
    out.max_px = std::max(out.max_px, d);
    ++n;
  });
  out.mean_px /= n;
  return out;
}

// The mean lag [s] of the TS minimum over those phases.
double MeasuredTsLag(double v_px_s, const TimeSurfaceOptions& o) {
  return MeasuredTsMinimumOffset(v_px_s, o).mean_px / v_px_s;
}

TEST(LagModel, InverseMillsRatioRootSolvesItsEquation) {
  for (double r : {1e-3, 0.05, 0.3, 1.0, 3.0, 40.0, 5e3}) {
    const double a = InverseMillsRatioRoot(r);
    const double ratio =
        std::exp(-0.5 * a * a) / std::sqrt(2 * M_PI) / (0.5 * std::erfc(-a / std::sqrt(2.0)));
    if (r < 30) {
      EXPECT_NEAR(ratio / r, 1.0, 1e-9) << r;
    }
    EXPECT_GT(InverseMillsRatioRoot(r), InverseMillsRatioRoot(r * 1.1)) << r;  // decreasing
  }
  EXPECT_NEAR(BlurKernelSigmaPx(5, 0.0), 1.0, 1e-6);  // binomial 1 4 6 4 1
  EXPECT_EQ(BlurKernelSigmaPx(1, 0.0), 0.0);
  EXPECT_NEAR(BlurKernelSigmaPx(15, 2.0), 2.0, 0.02);  // truncated at 3.5 sigma
}

TEST(LagModel, LimitsOfTheTimeSurfaceLag) {
  const double tau = 0.03;
  EXPECT_EQ(TimeSurfaceLagS(0.0, tau, 1.0), tau);
  EXPECT_NEAR(TimeSurfaceLagS(0.01, tau, 1.0), tau, 1e-4);  // slow: the exponential's mean
  EXPECT_EQ(TimeSurfaceLagS(100.0, tau, 0.0), 0.0);         // no blur: the ridge is the edge
  double prev = tau;
  for (double v : {1.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 1e4}) {
    const double lag = TimeSurfaceLagS(v, tau, 1.0);
    EXPECT_LT(lag, prev) << v;  // faster edges lag less
    EXPECT_GT(lag, 0) << v;
    prev = lag;
    // Longer decay or more blur: more lag.
    EXPECT_GT(TimeSurfaceLagS(v, 2 * tau, 1.0), lag) << v;
    EXPECT_GT(TimeSurfaceLagS(v, tau, 2.0), lag) << v;
  }
  EXPECT_EQ(TimeSurfaceLagS(-100.0, tau, 1.0), TimeSurfaceLagS(100.0, tau, 1.0));
}

TEST(LagModel, PredictsTheRealTimeSurfaceMinimumOnAMovingEdge) {
  TimeSurfaceOptions o;  // decay 30 ms, 5x5 binomial blur: the paper's
  const double sigma = BlurKernelSigmaPx(o.blur_kernel, o.blur_sigma);
  for (double v : {30.0, 100.0, 300.0, 1000.0}) {
    const double model = TimeSurfaceLagS(v, o.decay_s, sigma);
    const double measured = MeasuredTsLag(v, o);
    std::printf("edge %6.0f px/s: TS lag measured %6.2f ms, model %6.2f ms\n", v, 1e3 * measured,
                1e3 * model);
    // Pixel sampling and the bicubic read: within a quarter pixel of motion.
    EXPECT_NEAR(measured, model, 0.25 / v) << v;
  }
  // A shorter decay lags less, as the model says.
  o.decay_s = 0.01;
  const double model = TimeSurfaceLagS(100.0, o.decay_s, sigma);
  EXPECT_NEAR(MeasuredTsLag(100.0, o), model, 0.25 / 100.0);
  EXPECT_LT(model, TimeSurfaceLagS(100.0, 0.03, sigma));
}

// lag_compensation: offset_free (ESVO2's OS-TS). The minimum sits at the
// newest column that fired, within about a pixel behind the edge at the frame
// time whatever the speed (the plain TS: 0.7-2.2 px, growing with it): half
// a pixel on average (the phase of the edge within that pixel), up to 0.8 px
// for fast edges, whose high trail pulls the bicubic minimum back a little.
// OffsetFreeLagS (0.5 px of motion) is within 0.3 px of it.
TEST(LagModel, OffsetFreeTimeSurfaceMinimumSitsAtTheEdge) {
  TimeSurfaceOptions plain;
  TimeSurfaceOptions os;
  os.lag_compensation = "offset_free";
  for (double v : {30.0, 100.0, 300.0, 1000.0}) {
    const TsMinimumOffset a = MeasuredTsMinimumOffset(v, plain), b = MeasuredTsMinimumOffset(v, os);
    std::printf(
        "edge %6.0f px/s: minimum behind the edge: TS %.2f px (%.2f ms), offset-free TS %.2f px "
        "[%.2f, %.2f] (%.2f ms)\n",
        v, a.mean_px, 1e3 * a.mean_px / v, b.mean_px, b.min_px, b.max_px, 1e3 * b.mean_px / v);
    EXPECT_GE(b.min_px, -0.05) << v;  // never ahead of the edge
    EXPECT_LE(b.max_px, 1.3) << v;
    EXPECT_NEAR(b.mean_px, 0.6, 0.2) << v;
    EXPECT_LT(b.mean_px, a.mean_px - 0.15) << v;
    EXPECT_NEAR(OffsetFreeLagS(v, os.decay_s), b.mean_px / v, 0.3 / v) << v;
  }
}

TEST(LagModel, NewestEventNearTheOffsetFreeMinimumIsTheEdgesNewestColumn) {
  // lag_compensation *_age reads the TS's clock where the solved points sit
  // (solvers/vo/lag_compensation.h MeasureLag): around the offset-free
  // minimum the newest event is the newest column the edge crossed (330),
  // (x_e - 330) / v ago, whatever the phase and speed.
  const StereoRig rig = test::SmallRig(kW, kH);
  TimeSurfaceOptions o;
  o.lag_compensation = "offset_free_predict_age";
  for (double v : {30.0, 100.0, 300.0, 1000.0}) {
    TimeSurface ts(rig, CameraSide::kLeft, o);
    ForEachEdgePhase(&ts, v, [&](double x_e, int64_t t) {
      const double x_min = MinimumColumn(*ts.Build(t), x_e - 6, x_e + 4);
      double x = -1, y = -1, age = -1;
      ASSERT_TRUE(ts.NewestEventNear(x_min, kH / 2, t, &x, &y, &age)) << v << " " << x_e;
      EXPECT_EQ(x, 330.0) << v << " " << x_e;
      EXPECT_NEAR(age, (x_e - 330.0) / v, 2e-9) << v << " " << x_e;
      // Far ahead of the edge (no event in the 4x4): none.
      EXPECT_FALSE(ts.NewestEventNear(x_e + 4, kH / 2, t, &x, &y, &age));
    });
  }
  // A pixel older than ln(510) decays holds no event (the 8-bit TS's 0).
  EXPECT_NEAR(kOffsetFreeMaxAgeDecays, std::log(255.0 / kOffsetFreeMinValue), 1e-12);
  TimeSurface ts(rig, CameraSide::kLeft, o);
  ts.AddEvents(MovingEdge(100.0, 11).All());  // column 10 at 0.1 s
  double x, y, age;
  EXPECT_TRUE(ts.NewestEventNear(10.2, kH / 2, 100'000'000 + 180'000'000, &x, &y, &age));  // 180 ms
  EXPECT_NEAR(age, 0.18, 1e-9);
  EXPECT_FALSE(ts.NewestEventNear(10.2, kH / 2, 100'000'000 + 190'000'000, &x, &y, &age));  // 190 ms
}

TEST(LagModel, EventMapCentreLagsByHalfItsWindow) {
  // A band of 2..4 columns (about the blur's width) has one minimum, at its
  // centre: W / 2 behind the newest event. A wider band is flat inside (every
  // pixel 255 before the blur), so its "lag" is anywhere in [0, W]: wherever
  // the prediction put the points; W / 2 is its centre.
  const StereoRig rig = test::SmallRig(kW, kH);
  for (int columns : {2, 3, 4})
    for (double v : {100.0, 400.0}) {
      EventMapOptions o;
      o.num_events = columns * kH;  // the latest `columns` columns
      EventMap em(rig, CameraSide::kLeft, o);
      em.AddEvents(MovingEdge(v, 331).All());  // up to the edge at column 330
      const double x_e = 330.0;
      const auto img = em.Build(static_cast<int64_t>(std::llround(x_e / v * 1e9)));
      const double x_min = MinimumColumn(*img, 300, 338);
      const double window_s = (columns - 1) / v;  // newest - oldest event used
      EXPECT_NEAR((x_e - x_min) / v, window_s / 2, 0.01 / v) << columns << " columns at " << v << " px/s";
    }
  // Wide: flat bottom (0 over the inner columns).
  EventMapOptions o;
  o.num_events = 40 * kH;
  EventMap em(rig, CameraSide::kLeft, o);
  em.AddEvents(MovingEdge(100.0, 331).All());
  const auto img = em.Build(static_cast<int64_t>(std::llround(3.3 * 1e9)));
  EXPECT_EQ(img->at(300, kH / 2), img->at(320, kH / 2));
}

// profile: age_ramp (and rank_ramp): the EM's band slopes up to its newest
// edge, so it has one minimum (the flat EM's wide band has none), where the
// ramp model puts it (EventMapRampLagS: R / 3 behind the newest column for a
// narrow band, ~2.4 px for 40 columns); with offset_free the minimum is the
// newest column itself, within a pixel behind the edge at the frame time.
TEST(LagModel, AgeRampedEventMapHasItsMinimumAtTheNewestEdge) {
  const StereoRig rig = test::SmallRig(kW, kH);
  const double sigma = BlurKernelSigmaPx(5, 0.0);
  for (double v : {30.0, 100.0, 300.0}) {
    const EventStream s = MovingEdge(v, 340);
    for (int columns : {3, 10, 40}) {
      EventMapOptions flat, ramp, rank, of;
      flat.num_events = ramp.num_events = rank.num_events = of.num_events = columns * kH;
      ramp.profile = of.profile = "age_ramp";
      rank.profile = "rank_ramp";
      of.lag_compensation = "offset_free";
      EventMap em_flat(rig, CameraSide::kLeft, flat), em_ramp(rig, CameraSide::kLeft, ramp),
          em_rank(rig, CameraSide::kLeft, rank), em_of(rig, CameraSide::kLeft, of);
      size_t fed = 0;
      double of_min_px = 1e30, of_max_px = -1e30;
      for (int k = 0; k < 5; ++k) {
        // The edge at x_e, 330 <= x_e < 331: the newest column is 330.
        const double x_e = 330.0 + k / 5.0;
        const int64_t t = static_cast<int64_t>(std::llround(x_e / v * 1e9));
        const size_t upto = s.UpperBound(t);
        for (EventMap* em : {&em_flat, &em_ramp, &em_rank, &em_of}) em->AddEvents(s.SliceIndex(fed, upto));
        fed = upto;
        const auto img_ramp = em_ramp.Build(t), img_rank = em_rank.Build(t), img_of = em_of.Build(t);
        const auto img_flat = em_flat.Build(t);
        // The ramp: 255 at the newest column down to 255 / n at the oldest
        // (n events; one mean event interval after the ramp's zero).
        const int n = columns * kH;
        const std::vector<float> pos = em_ramp.BuildPositive(t);
        EXPECT_FLOAT_EQ(pos[kH / 2 * kW + 330], 255.f);
        EXPECT_NEAR(pos[kH / 2 * kW + 331 - columns], 255.0 / n, 1e-4);
        EXPECT_EQ(pos[kH / 2 * kW + 330 - columns], 0.f);  // outside the window
        // rank_ramp: the same ramp by index. A column's events share one
        // stamp here, so their ranks split it over 255 / columns by row; the
        // minimum stays with the age ramp's.
        for (int x = 331 - columns; x <= 330; ++x)
          EXPECT_NEAR(img_rank->at(x, kH / 2), img_ramp->at(x, kH / 2), 255.0 / columns) << x;
        if (columns >= 10) {
          EXPECT_NEAR(MinimumColumn(*img_rank, 280, 338), MinimumColumn(*img_ramp, 280, 338), 0.5) << columns;
        }
        // One minimum where the model puts it: the continuous ramp on the
        // pixel grid (a column covers [c - 0.5, c + 0.5]: the ramp is a
        // pixel longer, its step half a pixel ahead of the newest column).
        const double x_min = MinimumColumn(*img_ramp, 280, 338);
        const double ramp_s = (columns - 1) / v * n / (n - 1.0);  // the ramp's zero to the newest column
        const double model_px = v * EventMapRampLagS(v, ramp_s + 1 / v, sigma) - 0.5;
        EXPECT_NEAR(330.0 - x_min, model_px, 0.25) << columns << " columns at " << v << " px/s";
        EXPECT_NEAR(em_ramp.ExpectedLagS(v), (x_e - 330.0 + model_px) / v, 1e-9);
        double m, left, right;
        img_ramp->Sample(x_min, kH / 2, &m, nullptr, nullptr);
        img_ramp->Sample(x_min - 1, kH / 2, &left, nullptr, nullptr);
        img_ramp->Sample(x_min + 1, kH / 2, &right, nullptr, nullptr);
        EXPECT_GT(left - m, 0.5) << columns;  // strictly lower than a pixel either side
        EXPECT_GT(right - m, 0.5) << columns;
        // Offset-free: at the newest column.
        const double d = x_e - MinimumColumn(*img_of, 280, 338);
        of_min_px = std::min(of_min_px, d);
        of_max_px = std::max(of_max_px, d);
        // The flat EM of a wide band: the same value over its inside (no
        // unique minimum), 30 of its 40 columns.
        if (columns == 40) {
          for (int x = 296; x <= 326; ++x) EXPECT_EQ(img_flat->at(x, kH / 2), img_flat->at(326, kH / 2)) << x;
          EXPECT_LT(img_ramp->at(326, kH / 2), img_ramp->at(310, kH / 2) - 80);  // the ramp slopes
        }
      }
      const double ramp_s = (columns - 1) / v * columns * kH / (columns * kH - 1.0) + 1 / v;
      std::printf(
          "edge %4.0f px/s, %2d columns: age-ramped EM minimum %.2f px behind the newest column (model "
          "%.2f px); offset-free: [%.2f, %.2f] px behind the edge\n",
          v, columns,
          330.0 -
              MinimumColumn(*em_ramp.Build(static_cast<int64_t>(std::llround(330.0 / v * 1e9))), 280, 338),
          v * EventMapRampLagS(v, ramp_s, sigma) - 0.5, of_min_px, of_max_px);
      EXPECT_GE(of_min_px, -0.05) << columns << " " << v;  // never ahead of the edge
      // The newest column is up to 0.8 px behind these phases; a long ramp's
      // trail (nearly 255 a column behind) pulls the bicubic minimum back by
      // up to 0.3 px more, as the offset-free TS's fast edges.
      EXPECT_LE(of_max_px, 1.15) << columns << " " << v;
    }
  }
  // ramp_floor f: the oldest holds ~255 f, the ramp still slopes to the
  // newest column, where the minimum stays (blurred: as the model with the
  // floor says; offset-free: on the newest column).
  for (const char* lag : {"none", "offset_free"}) {
    EventMapOptions o;
    o.num_events = 40 * kH;
    o.profile = "age_ramp";
    o.ramp_floor = 0.25;
    o.lag_compensation = lag;
    EventMap em(rig, CameraSide::kLeft, o);
    em.AddEvents(MovingEdge(100.0, 331).All());
    const int64_t t = static_cast<int64_t>(std::llround(3.3 * 1e9));
    const int n = 40 * kH;
    EXPECT_NEAR(em.BuildPositive(t)[kH / 2 * kW + 291], 255.0 * (0.25 + 0.75 / n), 1e-3);
    const double x_min = MinimumColumn(*em.Build(t), 280, 338);
    const double model_px = 100.0 * EventMapRampLagS(100.0, 0.39 * n / (n - 1.0) + 0.01, sigma, 0.25) - 0.5;
    std::printf(
        "ramp_floor 0.25 (evtrack's EM4000 / EM5000), 40 columns, %s: minimum %.2f px behind the newest "
        "column (model %.2f px)\n",
        lag, 330.0 - x_min, model_px);
    if (std::string(lag) == "none") {
      EXPECT_NEAR(330.0 - x_min, model_px, 0.25);
      EXPECT_NEAR(em.ExpectedLagS(100.0), model_px / 100.0, 1e-9);
    } else {
      EXPECT_NEAR(330.0 - x_min, 0.0, 0.35);
    }
  }
  // The model's limits: R / 3 for a narrow band, ~2.36 px for L = 40 sigma.
  EXPECT_NEAR(EventMapRampLagS(100.0, 1e-4, 1.0), 1e-4 / 3, 1e-8);
  EXPECT_NEAR(EventMapRampLagS(0.0, 0.01, 1.0), 0.01 / 3, 1e-12);
  EXPECT_NEAR(100.0 * EventMapRampLagS(100.0, 0.4, 1.0), 2.3576, 1e-3);
  EXPECT_EQ(EventMapRampLagS(100.0, 0.4, 0.0), 0.0);
  EXPECT_NEAR(EventMapRampLagS(0.0, 0.01, 1.0, 0.5), 0.01 * (0.5 / 6 + 0.25) / 0.75, 1e-12);
  EXPECT_GT(EventMapRampLagS(100.0, 0.4, 1.0, 0.5),
            EventMapRampLagS(100.0, 0.4, 1.0));  // flatter: further back
}

TEST(LagModel, RepresentationsReportTheirLagAndCheckTheOption) {
  const StereoRig rig = test::SmallRig(kW, kH);
  TimeSurfaceOptions to;
  to.decay_s = 0.02;
  to.lag_compensation = "predict";
  const TimeSurface ts(rig, CameraSide::kLeft, to);
  EXPECT_EQ(ts.lag_compensation(), LagCompensation::kPredict);
  EXPECT_NEAR(ts.ExpectedLagS(150.0), TimeSurfaceLagS(150.0, 0.02, 1.0),
              5e-4 * TimeSurfaceLagS(150.0, 0.02, 1.0));
  // The table against the function, between and outside its nodes.
  const TimeSurfaceLagTable table(0.03, 1.0);
  for (double v : {0.01, 0.1, 0.37, 3.3, 47.0, 100.0, 777.7, 1e4, 1e5, 3e5}) {
    const double exact = TimeSurfaceLagS(v, 0.03, 1.0);
    EXPECT_NEAR(table.LagS(v), exact, 5e-4 * exact) << v;
    EXPECT_EQ(table.LagS(-v), table.LagS(v));
  }
  EventMapOptions eo;
  eo.num_events = 3 * kH;
  eo.lag_compensation = "warp_point";
  EventMap em(rig, CameraSide::kLeft, eo);
  EXPECT_EQ(em.lag_compensation(), LagCompensation::kWarpPoint);
  em.AddEvents(MovingEdge(100.0, 331).All());      // the last 3 columns: 3.28 .. 3.30 s
  em.Build(3'300'000'000LL + 5'000'000LL);         // 5 ms after the newest event
  EXPECT_NEAR(em.ExpectedLagS(0.0), 0.015, 1e-9);  // to the window's middle, 3.29 s
  EXPECT_NEAR(em.ExpectedLagS(500.0), 0.015, 1e-9);
  // Errors name the key.
  std::string why;
  to.lag_compensation = "sideways";
  EXPECT_FALSE(to.Check(&why));
  EXPECT_NE(why.find("lag_compensation"), std::string::npos) << why;
  eo.lag_compensation = "predict";
  eo.stamp = "window_middle";
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_NE(why.find("em.lag_compensation"), std::string::npos) << why;
  EXPECT_NE(why.find("stamp: frame"), std::string::npos) << why;
  eo.stamp = "frame";
  eo.lag_compensation = "offset_free";  // needs a ramp (profile: flat is all 255)
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_NE(why.find("no trail"), std::string::npos) << why;
  to.lag_compensation = "offset_free";
  EXPECT_TRUE(to.Check(&why)) << why;
  EXPECT_EQ(TimeSurface(rig, CameraSide::kLeft, to).lag_compensation(), LagCompensation::kOffsetFree);
  to.lag_compensation = "offset_free_predict";
  const TimeSurface osp(rig, CameraSide::kLeft, to);
  EXPECT_EQ(osp.lag_compensation(), LagCompensation::kOffsetFreePredict);
  EXPECT_DOUBLE_EQ(osp.ExpectedLagS(100.0), 0.005);  // half a pixel at 100 px/s
  EXPECT_DOUBLE_EQ(osp.ExpectedLagS(-100.0), 0.005);
  EXPECT_DOUBLE_EQ(osp.ExpectedLagS(1.0), 0.02);  // capped at the decay
  EXPECT_DOUBLE_EQ(osp.ExpectedLagS(0.0), 0.02);
  EXPECT_TRUE(LagCompensationPredicts(LagCompensation::kOffsetFreePredict));
  EXPECT_TRUE(LagCompensationPredicts(LagCompensation::kPredict));
  EXPECT_FALSE(LagCompensationPredicts(LagCompensation::kWarp));
  EXPECT_TRUE(LagCompensationOffsetFree(LagCompensation::kOffsetFreePredict));
  EXPECT_FALSE(LagCompensationOffsetFree(LagCompensation::kPredict));
  EXPECT_TRUE(LagCompensationInTracker(LagCompensation::kOffsetFreePredict));
  eo.lag_compensation = "offset_free_predict";
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_FALSE(LagCompensationInTracker(LagCompensation::kOffsetFree));
  EXPECT_FALSE(LagCompensationInTracker(LagCompensation::kNone));
  EXPECT_TRUE(LagCompensationInTracker(LagCompensation::kPredict));
  EXPECT_EQ(TimeSurfaceOptions().lag_compensation, "none");
  // The *_age modes: predict, measured after the solve; the TS's is offset-free.
  for (const char* name : {"predict_age", "offset_free_predict_age"}) {
    LagCompensation l;
    ASSERT_TRUE(ParseLagCompensation(name, &l)) << name;
    EXPECT_TRUE(LagCompensationPredicts(l) && LagCompensationMeasuresAge(l) && LagCompensationInTracker(l));
    EXPECT_EQ(LagCompensationOffsetFree(l), std::string(name) == "offset_free_predict_age");
    EXPECT_NE(LagCompensationNames().find(name), std::string::npos);
  }
  EXPECT_FALSE(LagCompensationMeasuresAge(LagCompensation::kOffsetFreePredict));
  eo.lag_compensation = "predict_age";  // the EM reads the TS's clock
  EXPECT_TRUE(eo.Check(&why)) << why;
  eo.lag_compensation = "offset_free_predict_age";
  EXPECT_FALSE(eo.Check(&why));  // profile: flat has no trail
  EXPECT_NE(why.find("em.lag_compensation"), std::string::npos) << why;
  EXPECT_NE(why.find("profile: age_ramp"), std::string::npos) << why;
  eo.profile = "age_ramp";  // a ramp has one
  EXPECT_TRUE(eo.Check(&why)) << why;
  eo.profile = "rank_ramp";
  EXPECT_TRUE(eo.Check(&why)) << why;
  eo.profile = "sloped";
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_NE(why.find("em.profile"), std::string::npos) << why;
  EXPECT_NE(why.find("age_ramp"), std::string::npos) << why;
  EXPECT_EQ(EventMapOptions().profile, "flat");
  eo.profile = "age_ramp";
  eo.ramp_floor = 1.0;  // [0, 1)
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_NE(why.find("em.ramp_floor"), std::string::npos) << why;
  eo.ramp_floor = 0.5;
  EXPECT_TRUE(eo.Check(&why)) << why;
  eo.profile = "flat";  // no ramp, no floor
  eo.lag_compensation = "none";
  EXPECT_FALSE(eo.Check(&why));
  EXPECT_NE(why.find("em.ramp_floor"), std::string::npos) << why;
}

}  // namespace
}  // namespace evtrack
