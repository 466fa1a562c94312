#include "solvers/representation_policy.h"

#include <gtest/gtest.h>

namespace evtrack {
namespace {

FrameContext Ctx(double lambda_esvo, double lambda_canonical = 1e9) {
  FrameContext c;
  c.lambda_esvo = lambda_esvo;
  c.lambda_canonical = lambda_canonical;
  return c;
}

TEST(Policy, TsemSwitchesExactlyBelowThreshold) {
  YamlReader r = YamlReader::FromString("lambda_threshold: 31\n", "p.yaml");
  auto p = CreatePolicy("tsem", &r);
  EXPECT_EQ(p->name(), "tsem");
  EXPECT_EQ(p->lambda_mode(), LambdaMode::kEsvo);
  EXPECT_EQ(p->Decide(Ctx(30.999999)), RepresentationKind::kEm);
  EXPECT_EQ(p->Decide(Ctx(31.0)), RepresentationKind::kTs);  // not below: stays TS
  EXPECT_EQ(p->Decide(Ctx(31.000001)), RepresentationKind::kTs);
  EXPECT_EQ(p->Decide(Ctx(0.0)), RepresentationKind::kEm);
  // Decided afresh each frame (no hysteresis).
  EXPECT_EQ(p->Decide(Ctx(500.0)), RepresentationKind::kTs);
  EXPECT_TRUE(p->MayUse(RepresentationKind::kEm));
}

TEST(Policy, TsemCanonicalModeUsesCanonicalLambda) {
  YamlReader r = YamlReader::FromString("lambda_mode: canonical\nlambda_threshold: 1000\n", "p.yaml");
  auto p = CreatePolicy("tsem", &r);
  EXPECT_EQ(p->lambda_mode(), LambdaMode::kCanonical);
  EXPECT_EQ(p->Decide(Ctx(0.0, 2000.0)), RepresentationKind::kTs);
  EXPECT_EQ(p->Decide(Ctx(1e9, 999.0)), RepresentationKind::kEm);
}

TEST(Policy, FixedPoliciesAndDefaults) {
  auto ts = CreatePolicy("ts", nullptr);
  auto em = CreatePolicy("em", nullptr);
  auto tsem = CreatePolicy("tsem", nullptr);
  EXPECT_EQ(ts->Decide(Ctx(0.0)), RepresentationKind::kTs);
  EXPECT_EQ(em->Decide(Ctx(1e9)), RepresentationKind::kEm);
  EXPECT_FALSE(ts->MayUse(RepresentationKind::kEm));
  EXPECT_FALSE(em->MayUse(RepresentationKind::kTs));
  EXPECT_EQ(dynamic_cast<TsEmThresholdPolicy*>(tsem.get())->lambda_threshold(), 31.0);
  EXPECT_EQ(tsem->ToYaml()["lambda_threshold"].as<double>(), 31.0);
}

TEST(Policy, ErrorsNameFileAndKey) {
  {
    YamlReader r = YamlReader::FromString("name: tsemm\n", "cfg.yaml");
    try {
      CreatePolicy("tsemm", &r);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cfg.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("tsem"), std::string::npos) << e.what();
    }
  }
  {
    YamlReader r = YamlReader::FromString("lambda_treshold: 31\n", "cfg.yaml");
    try {
      CreatePolicy("tsem", &r);
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("lambda_treshold"), std::string::npos) << e.what();
    }
  }
  {
    YamlReader r = YamlReader::FromString("lambda_mode: fast\n", "cfg.yaml");
    EXPECT_THROW(CreatePolicy("ts", &r), Error);
  }
  {
    YamlReader r = YamlReader::FromString("lambda_threshold: -1\n", "cfg.yaml");
    EXPECT_THROW(CreatePolicy("tsem", &r), Error);
  }
}

// A new policy is one class plus one registration.
class HysteresisPolicy : public RepresentationPolicy {
 public:
  std::string name() const override { return "hyst"; }
  RepresentationKind Decide(const FrameContext& c) override {
    const double th = c.has_previous && c.previous == RepresentationKind::kEm ? 50.0 : 31.0;
    return c.lambda_esvo < th ? RepresentationKind::kEm : RepresentationKind::kTs;
  }
  bool MayUse(RepresentationKind) const override { return true; }
};

TEST(Policy, RegisterANewPolicyByName) {
  RegisterPolicy("hyst", [](YamlReader* o) -> std::unique_ptr<RepresentationPolicy> {
    if (o) o->Finish();
    return std::make_unique<HysteresisPolicy>();
  });
  auto p = CreatePolicy("hyst", nullptr);
  FrameContext c = Ctx(40.0);
  EXPECT_EQ(p->Decide(c), RepresentationKind::kTs);
  c.has_previous = true;
  c.previous = RepresentationKind::kEm;
  EXPECT_EQ(p->Decide(c), RepresentationKind::kEm);
  const auto names = RegisteredPolicies();
  for (const char* n : {"ts", "em", "tsem", "hyst"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

}  // namespace
}  // namespace evtrack
