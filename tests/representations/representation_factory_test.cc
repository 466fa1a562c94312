#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/status.h"
#include "representations/event_map.h"
#include "representations/representation.h"
#include "representations/time_surface.h"
#include "tests/representations/test_util.h"

namespace evtrack {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& name, const std::string& yaml) {
  YamlReader r = YamlReader::FromString(yaml, "configs/x.yaml");
  try {
    CreateRepresentation(name, &r, test::SmallRig());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RepresentationFactory, BuiltinNames) {
  const std::vector<std::string> names = RepresentationNames();
  EXPECT_THAT(names, ::testing::IsSupersetOf({"em", "ts"}));
}

TEST(RepresentationFactory, CreatesByNameWithDefaultsOrYaml) {
  const StereoRig rig = test::SmallRig();
  auto ts = CreateRepresentation("ts", nullptr, rig);
  ASSERT_NE(ts, nullptr);
  EXPECT_EQ(ts->name(), "ts");
  EXPECT_EQ(dynamic_cast<TimeSurface*>(ts.get())->options().decay_s, 0.03);
  YamlReader r = YamlReader::FromString("num_events: 2000\nstamp: window_middle\nblur_kernel: 3\n");
  auto em = CreateRepresentation("em", &r, rig);
  ASSERT_NE(em, nullptr);
  EXPECT_EQ(em->name(), "em");
  const auto* e = dynamic_cast<EventMap*>(em.get());
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->options().num_events, 2000);
  EXPECT_EQ(e->options().stamp, "window_middle");
  EXPECT_EQ(e->options().blur_kernel, 3);
  EXPECT_EQ(em->width(), 40);
  EXPECT_EQ(em->height(), 30);
}

TEST(RepresentationFactory, ErrorsNameFileAndKey) {
  EXPECT_THAT(ErrorOf("ts", "decay: 0.03\n"), HasSubstr("configs/x.yaml: key 'decay'"));
  EXPECT_THAT(ErrorOf("ts", "decay_s: fast\n"), HasSubstr("configs/x.yaml: key 'decay_s'"));
  EXPECT_THAT(ErrorOf("ts", "decay_s: -1\n"), HasSubstr("key 'decay_s': must be"));
  EXPECT_THAT(ErrorOf("ts", "blur_kernel: 4\n"), HasSubstr("key 'blur_kernel'"));
  EXPECT_THAT(ErrorOf("ts", "polarity: up\n"), HasSubstr("key 'polarity'"));
  EXPECT_THAT(ErrorOf("em", "num_events: 0\n"), HasSubstr("key 'num_events'"));
  EXPECT_THAT(ErrorOf("em", "decay_s: 0.03\n"), HasSubstr("key 'decay_s': is not a known key"));
  EXPECT_THAT(ErrorOf("sobel", ""), HasSubstr("unknown representation 'sobel' (known: em, ts"));
  // Nested maps report the full key.
  YamlReader top = YamlReader::FromString("representation:\n  em:\n    num_events: -3\n", "t.yaml");
  YamlReader child = top.Child("representation").Child("em");
  try {
    CreateRepresentation("em", &child, test::SmallRig());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("t.yaml: key 'representation.em.num_events'"));
  }
}

TEST(RepresentationFactory, RejectsRigWithoutRectifiedCamera) {
  StereoRig rig;
  EXPECT_THROW(CreateRepresentation("ts", nullptr, rig), Error);
}

// A third representation is one class + one registration.
class CountImage : public Representation {
 public:
  explicit CountImage(const StereoRig& rig)
      : w_(rig.rectified.width), h_(rig.rectified.height), count_(w_ * h_) {}
  std::string name() const override { return "count"; }
  void AddEvents(const EventView& ev) override {
    for (size_t i = 0; i < ev.size; ++i)
      if (ev.x[i] < w_ && ev.y[i] < h_) count_[ev.y[i] * w_ + ev.x[i]] += 1.f;
    added_ += ev.size;
  }
  std::shared_ptr<const TrackingImage> Build(int64_t t_ns) override {
    std::vector<float> v = BuildPositive(t_ns);
    for (float& x : v) x = 255.f - std::min(255.f, x);
    return std::make_shared<const TrackingImage>(w_, h_, std::move(v), std::vector<uint8_t>(), t_ns);
  }
  std::vector<float> BuildPositive(int64_t) override { return count_; }
  uint64_t events_added() const override { return added_; }
  int width() const override { return w_; }
  int height() const override { return h_; }

 private:
  int w_, h_;
  std::vector<float> count_;
  uint64_t added_ = 0;
};

TEST(RepresentationFactory, UserRegisteredRepresentation) {
  RegisterRepresentation("count_test", [](YamlReader* o, const StereoRig& rig, CameraSide) {
    if (o) o->Finish();
    return std::make_unique<CountImage>(rig);
  });
  EXPECT_THAT(RepresentationNames(), ::testing::Contains("count_test"));
  auto rep = CreateRepresentation("count_test", nullptr, test::SmallRig());
  EventStream s = test::Stream({{3, 2, 0, 1}, {3, 2, 1, 0}});
  rep->AddEvents(s.All());
  EXPECT_EQ(rep->Build(1)->at(3, 2), 253.f);
  EXPECT_DEATH(RegisterRepresentation("ts",
                                      [](YamlReader*, const StereoRig& rig, CameraSide) {
                                        return std::unique_ptr<Representation>(new CountImage(rig));
                                      }),
               "registered twice");
}

}  // namespace
}  // namespace evtrack

namespace evtrack {
namespace {

TEST(RepresentationFactory, BuiltImagesAreIndependentOfLaterEvents) {
  for (const std::string name : {"ts", "em"}) {
    auto rep = CreateRepresentation(name, nullptr, test::SmallRig());
    EventStream a = test::Stream({{10, 10, 0, 1}});
    rep->AddEvents(a.All());
    const auto first = rep->Build(0);
    const std::vector<float> before = first->values();
    EventStream b = test::Stream({{20, 20, 1, 1}});
    rep->AddEvents(b.All());
    const auto second = rep->Build(1);
    EXPECT_EQ(first->values(), before) << name;
    EXPECT_LT(second->at(20, 20), 255.f) << name;
    EXPECT_EQ(first->at(20, 20), 255.f) << name;
    EXPECT_EQ(rep->events_added(), 2u);
  }
}

TEST(RepresentationFactory, RightCameraOfMonocularRigIsAnError) {
  StereoRig rig = test::SmallRig();
  rig.has_right = false;
  EXPECT_THROW(CreateRepresentation("ts", nullptr, rig, CameraSide::kRight), Error);
  EXPECT_NO_THROW(CreateRepresentation("ts", nullptr, rig, CameraSide::kLeft));
}

}  // namespace
}  // namespace evtrack
