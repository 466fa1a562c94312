// ESIM-style event generator: counts, polarities and times against closed forms.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/event_generator.h"

namespace evtrack {
namespace sim {
namespace {

EventGeneratorOptions Ideal(double C) {
  EventGeneratorOptions o;
  o.C_pos = o.C_neg = C;
  o.sigma_C = 0;
  o.refractory_us = 0;
  o.noise_rate_hz = 0;
  return o;
}

// Uniform image whose intensity goes linearly from i0 to i1 over `steps` steps of 1 ms.
EventStream Ramp(const EventGeneratorOptions& o, float i0, float i1, int steps, int w = 4, int h = 4) {
  EventGenerator g(w, h, o);
  std::vector<float> img(w * h, i0);
  const int64_t t0 = 1600000000000000000LL;
  g.Init(img.data(), t0);
  EventStream out;
  for (int k = 1; k <= steps; ++k) {
    std::fill(img.begin(), img.end(), i0 + (i1 - i0) * k / steps);
    g.Step(img.data(), t0 + k * 1000000LL, &out);
  }
  return out;
}

TEST(SimEventGenerator, FastLogIsAccurate) {
  double worst = 0;
  for (double x = 1e-3; x <= 1.0; x *= 1.01)
    worst = std::max(worst, std::abs(double(FastLog(float(x))) - std::log(double(float(x)))));
  EXPECT_LT(worst, 2e-6);
}

TEST(SimEventGenerator, CountOnABrightnessRampMatchesTheModel) {
  const float i0 = 0.1f, i1 = 0.8f;
  const double dL = std::log(1e-3 + i1) - std::log(1e-3 + i0);  // 2.07
  for (double C : {0.5, 0.3, 0.25}) {
    const EventStream up = Ramp(Ideal(C), i0, i1, 50);
    const size_t per_pixel = static_cast<size_t>(std::floor(dL / C));
    EXPECT_EQ(up.size(), 16 * per_pixel) << "C = " << C;
    EXPECT_EQ(up.CountPositive(), up.size());
    const EventStream down = Ramp(Ideal(C), i1, i0, 50);
    EXPECT_EQ(down.size(), 16 * per_pixel);
    EXPECT_EQ(down.CountPositive(), 0u);
  }
  // Halving the threshold doubles the count (to the floor).
  EXPECT_EQ(Ramp(Ideal(0.25), i0, i1, 50).size(), 16u * 8);
  EXPECT_EQ(Ramp(Ideal(0.5), i0, i1, 50).size(), 16u * 4);
}

TEST(SimEventGenerator, EventTimesInterpolateTheCrossings) {
  const float i0 = 0.1f, i1 = 0.8f;
  const double C = 0.3, L0 = std::log(1e-3 + i0);
  const EventStream ev = Ramp(Ideal(C), i0, i1, 50, 1, 1);
  ASSERT_EQ(ev.size(), 6u);
  const int64_t t0 = 1600000000000000000LL;
  for (size_t k = 0; k < ev.size(); ++k) {
    // I(t) linear over 50 ms: the k-th crossing at L0 + (k+1) C.
    const double I = std::exp(L0 + (k + 1) * C) - 1e-3;
    const double t_true_ns = (I - i0) / (i1 - i0) * 50e6;
    EXPECT_NEAR(double(ev.t_ns()[k] - t0), t_true_ns, 20e3) << k;  // within 20 us (steps are 1 ms)
    EXPECT_EQ(ev.t_ns()[k] % 1000, 0) << "whole microseconds";
  }
}

// A vertical edge, bright (0.8) left of e, dark (0.2) right, 1 px linear transition.
void Edge(std::vector<float>* img, int w, int h, double e) {
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double a = std::clamp(x - e + 0.5, 0.0, 1.0);  // 0 left of the edge, 1 right
      (*img)[y * w + x] = static_cast<float>(0.8 * (1 - a) + 0.2 * a);
    }
}

TEST(SimEventGenerator, PolarityFollowsAMovingEdge) {
  const int w = 40, h = 3;
  for (int dir : {+1, -1}) {
    EventGenerator g(w, h, Ideal(0.5));
    std::vector<float> img(w * h);
    const double e0 = dir > 0 ? 10 : 30, e1 = dir > 0 ? 30 : 10;
    Edge(&img, w, h, e0);
    g.Init(img.data(), 0);
    EventStream out;
    for (int k = 1; k <= 200; ++k) {
      Edge(&img, w, h, e0 + (e1 - e0) * k / 200.0);
      g.Step(img.data(), k * 1000000LL, &out);
    }
    ASSERT_GT(out.size(), 0u);
    ASSERT_TRUE(out.IsTimeSorted());
    // Moving right, the bright side grows: pixels go dark -> bright, ON events
    // only; moving left: bright -> dark, OFF only.
    EXPECT_EQ(out.CountPositive(), dir > 0 ? out.size() : 0u);
    // Each pixel the edge fully crossed fires floor(log(0.801/0.201)/0.5) = 2 events.
    std::vector<int> count(w, 0);
    std::vector<int64_t> first(w, -1);
    for (size_t i = 0; i < out.size(); ++i) {
      ++count[out.x()[i]];
      if (first[out.x()[i]] < 0) first[out.x()[i]] = out.t_ns()[i];
    }
    for (int x = 0; x < w; ++x) {
      if (x >= 12 && x <= 28) {
        EXPECT_EQ(count[x], 2 * h) << "x = " << x;
      }
      if (x < 9 || x > 31) {
        EXPECT_EQ(count[x], 0) << "x = " << x;
      }
    }
    // The edge reaches pixels in order of x.
    for (int x = 13; x <= 28; ++x) EXPECT_EQ(first[x] > first[x - 1], dir > 0) << x;
  }
}

TEST(SimEventGenerator, ThresholdMismatchHasTheConfiguredSpread) {
  EventGeneratorOptions o = Ideal(0.5);
  o.sigma_C = 0.05;
  o.seed = 9;
  EventGenerator g(100, 100, o);
  double s = 0, s2 = 0;
  for (int i = 0; i < 10000; ++i) {
    s += g.C_pos(i);
    s2 += g.C_pos(i) * g.C_pos(i);
  }
  const double mean = s / 1e4, sd = std::sqrt(s2 / 1e4 - mean * mean);
  EXPECT_NEAR(mean, 0.5, 0.003);
  EXPECT_NEAR(sd, 0.05, 0.003);
}

TEST(SimEventGenerator, RefractoryPeriodSpacesEvents) {
  for (int64_t refr : {0, 400}) {
    EventGeneratorOptions o = Ideal(0.5);
    o.refractory_us = refr;
    EventGenerator g(1, 1, o);
    float a = 0.05f, b = 0.95f;  // dL = 2.9: 5 crossings within one 1 ms step
    g.Init(&a, 0);
    EventStream out;
    g.Step(&b, 1000000, &out);
    if (refr == 0) {
      EXPECT_EQ(out.size(), 5u);
    } else {
      EXPECT_LT(out.size(), 5u);
      EXPECT_GE(out.size(), 2u);
      for (size_t i = 1; i < out.size(); ++i) EXPECT_GE(out.t_ns()[i] - out.t_ns()[i - 1], refr * 1000);
    }
  }
}

TEST(SimEventGenerator, BackgroundNoiseHasThePoissonRateAndIsSeeded) {
  EventGeneratorOptions o = Ideal(0.5);
  o.noise_rate_hz = 1.0;
  o.seed = 4;
  auto run = [&](uint64_t seed) {
    o.seed = seed;
    EventGenerator g(100, 100, o);
    std::vector<float> img(100 * 100, 0.5f);
    g.Init(img.data(), 0);
    EventStream out;
    for (int k = 1; k <= 500; ++k) g.Step(img.data(), k * 4000000LL, &out);  // 2 s
    EXPECT_EQ(g.noise_events(), out.size());
    EXPECT_EQ(g.signal_events(), 0u);
    return out;
  };
  const EventStream a = run(4), b = run(4), c = run(5);
  const double expected = 1.0 * 1e4 * 2.0;  // rate x pixels x seconds
  EXPECT_NEAR(double(a.size()), expected, 5 * std::sqrt(expected));
  EXPECT_NEAR(double(a.CountPositive()), a.size() / 2.0, 5 * std::sqrt(a.size() / 4.0));
  EXPECT_TRUE(a.IsTimeSorted());
  EXPECT_GT(a.t_front_ns(), 0);
  EXPECT_LE(a.t_back_ns(), 2000000000LL);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.t_ns(), b.t_ns());
  EXPECT_EQ(a.x(), b.x());
  EXPECT_NE(a.t_ns(), c.t_ns());
}

TEST(SimEventGenerator, OptionsCheckRejectsBadValues) {
  std::string why;
  EventGeneratorOptions o;
  EXPECT_TRUE(o.Check(&why));
  o.C_pos = 0;
  EXPECT_FALSE(o.Check(&why));
  o = EventGeneratorOptions();
  o.noise_rate_hz = -1;
  EXPECT_FALSE(o.Check(&why));
  o = EventGeneratorOptions();
  o.refractory_us = -5;
  EXPECT_FALSE(o.Check(&why));
}

}  // namespace
}  // namespace sim
}  // namespace evtrack
