// `evtrack render` end to end on a short built-in sequence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace evtrack {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct CliRun {
  int code = -1;
  std::string out;
};

CliRun Evtrack(const std::string& args) {
  CliRun r;
  FILE* p = popen((std::string(EVTRACK_BIN) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big endian).
bool PngSize(const std::string& path, int* w, int* h) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[24];
  if (!f.read(reinterpret_cast<char*>(b), 24)) return false;
  if (b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return false;
  *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
  *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
  return true;
}

std::string Fresh(const std::string& name) {
  const std::string d = std::string(EVTRACK_BINARY_DIR) + "/test_tmp/" + name;
  fs::remove_all(d);
  return d;
}

const char* kSeq = "--sequence simu_office_planar --duration 0.3";

TEST(AppsRender, WritesBothPngsAtTheRectifiedResolution) {
  const std::string d = Fresh("apps_render");
  for (const std::string rep : {"ts", "em"}) {
    const CliRun r =
        Evtrack(std::string("render ") + kSeq + " --rep " + rep + " --t 0.25 --out " + d + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    EXPECT_EQ(j["positive"], d + "/" + rep + "_0.25.png");
    EXPECT_EQ(j["negative"], d + "/" + rep + "_0.25_negative.png");
    EXPECT_GT(j["events"].get<uint64_t>(), 1000u);
    for (const std::string& png : {j["positive"].get<std::string>(), j["negative"].get<std::string>()}) {
      int w = 0, h = 0;
      ASSERT_TRUE(PngSize(png, &w, &h)) << png;
      EXPECT_EQ(w, 346);
      EXPECT_EQ(h, 260);
    }
  }
  // --num-events only changes the EM; the file names stay the same scheme.
  const CliRun r = Evtrack(std::string("render ") + kSeq + " --rep em --num-events 2000 --t 0.1 --out " + d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d + "/em_0.1.png"));
  EXPECT_TRUE(fs::exists(d + "/em_0.1_negative.png"));
}

TEST(AppsRender, BadInputIsAClearErrorWithNonZeroExit) {
  const std::string d = Fresh("apps_render_bad");
  CliRun r = Evtrack(std::string("render ") + kSeq + " --rep xx --t 0.1 --out " + d);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("unknown representation 'xx' (known: em, ts"));
  r = Evtrack(std::string("render ") + kSeq + " --t 9 --out " + d);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("after the end of the sequence"));
  r = Evtrack(std::string("render ") + kSeq + " --t 0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("--out DIR is required"));
  r = Evtrack(std::string("render ") + kSeq + " --t 0.1 --out " + d + " --decay 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown flag"));
  fs::create_directories(d);
  std::ofstream(d + "/bad.yaml") << "decay_s: 0.03\nblur: 5\n";
  r = Evtrack(std::string("render ") + kSeq + " --t 0.1 --out " + d + " --config " + d + "/bad.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr(d + "/bad.yaml: key 'blur': is not a known key"));
  r = Evtrack("render --sequence /nonexistent/seq --t 0.1 --out " + d);
  EXPECT_EQ(r.code, 1);
}

}  // namespace
}  // namespace evtrack
