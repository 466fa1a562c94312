// evtrack render: PNGs of a representation (TS / EM) and of its negative
// tracking image at one time of a sequence, at the rectified resolution.
#include <gflags/gflags.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/config.h"
#include "core/io/sequence.h"
#include "core/time.h"
#include "representations/render.h"
#include "representations/representation.h"

DEFINE_string(rep, "ts", "representation to render: ts (time surface) or em (event map)");
DEFINE_double(t, 0.0, "time in seconds from the start of the sequence");
DEFINE_int32(num_events, 0, "EM: number of latest events N (0 = the representation's default, 4000)");

namespace evtrack {
namespace app {
namespace {

int RunRender(const std::vector<std::string>& args) {
  if (!args.empty())
    return Fail("render", "unexpected argument '" + args[0] + "' (see evtrack render --help)");
  if (FLAGS_sequence.empty()) return Fail("render", "--sequence PATH|NAME is required");
  if (FLAGS_out.empty()) return Fail("render", "--out DIR is required");
  if (FLAGS_num_events < 0) return Fail("render", "--num-events must be >= 0");

  // Representation options: --config FILE (a YAML map of the representation's
  // keys), then --num-events on top for the EM.
  YamlReader options =
      FLAGS_config.empty() ? YamlReader::FromString("{}", "<defaults>") : YamlReader::FromFile(FLAGS_config);
  if (FLAGS_num_events > 0) {
    if (FLAGS_rep != "em") return Fail("render", "--num-events applies to --rep em only");
    YAML::Node node = options.node();
    node["num_events"] = FLAGS_num_events;
  }

  SequenceOpenOptions open;
  open.dataset_config = FLAGS_dataset;
  open.duration_s = FLAGS_duration;
  open.seed = FLAGS_seed;
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(FLAGS_sequence, open, &seq);
  if (!s.ok()) return Fail("render", s.message());

  RenderRequest req;
  req.rep = FLAGS_rep;
  req.t_s = FLAGS_t;
  req.out_dir = FLAGS_out;
  req.rep_options = &options;
  RenderResult res;
  s = RenderAt(*seq, req, &res);
  if (!s.ok()) return Fail("render", s.message());
  if (FLAGS_json) {
    nlohmann::json j = {{"rep", FLAGS_rep},
                        {"t_s", FLAGS_t},
                        {"t_ns", res.t_ns},
                        {"stamp_ns", res.stamp_ns},
                        {"width", res.width},
                        {"height", res.height},
                        {"events", res.events_read},
                        {"positive", res.positive_png},
                        {"negative", res.negative_png}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s at t = %s s (%s, %d x %d, %llu events read)\n  %s\n  %s\n", FLAGS_rep.c_str(),
                FormatRenderTime(FLAGS_t).c_str(), FormatSec9(res.t_ns).c_str(), res.width, res.height,
                static_cast<unsigned long long>(res.events_read), res.positive_png.c_str(),
                res.negative_png.c_str());
  }
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kRender, {"render",
              "writes PNGs of the TS / EM and their negative tracking images at a time",
              "evtrack render --sequence PATH|NAME --rep ts|em --t SECONDS --out DIR\n"
              "               [--num_events N] [--config REP.yaml]\n\n"
              "Writes DIR/<rep>_<t>.png (the representation, 0..255) and\n"
              "DIR/<rep>_<t>_negative.png (the tracking image 255 - G * I) at the rectified\n"
              "resolution, from the left camera's events with t <= start + SECONDS. <t> is SECONDS with\n"
              "trailing zeros removed (0.5, 1, 0.015). --config: a YAML map of the\n"
              "representation's keys, as under representations.ts / .em in a tracker config\n"
              "(ts: decay_s, blur_kernel, blur_sigma, polarity, median_filter, quantize_8bit,\n"
              "lag_compensation; em: num_events, blur_kernel, blur_sigma, polarity, stamp, profile,\n"
              "ramp_floor, trigger, every_n_check, quantize_8bit, lag_compensation). The offset_free*\n"
              "lag modes change the negative image (docs/lag.md); the other modes act in the tracker.",
              {"sequence", "rep", "t", "out", "num_events", "config", "dataset", "duration", "seed"},
              &RunRender});

}  // namespace app
}  // namespace evtrack
