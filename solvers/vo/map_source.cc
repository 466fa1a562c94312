#include "solvers/vo/map_source.h"

#include "core/cpu_time.h"
#include "core/registry.h"
#include "core/time.h"
#include "solvers/gt_map.h"
#include "solvers/mapping/stereo_map_source.h"

namespace evtrack {

namespace {

// "gt": the ground-truth map (solvers/gt_map.h) at gt_map.rate_hz; the first
// as soon as one event window has elapsed since the start.
class GtMapSource : public MapSource {
 public:
  GtMapSource(const GtMapOptions& options, const Sequence& seq) : options_(options) {
    const Trajectory* gt = seq.groundtruth();
    if (!gt || gt->empty())
      throw Error(seq.path() + ": --map gt needs ground-truth poses and this sequence has none");
    if (!seq.has_depth())
      throw Error(seq.path() +
                  ": --map gt needs ground-truth depth and this sequence has none (use --map stereo)");
    const Status s = seq.OpenDepth(&depth_);
    if (!s.ok()) throw Error(s.message());
    builder_ = std::make_unique<GtMapBuilder>(options_, seq.rig(), gt, depth_.get());
    dt_map_ = SecToNs(1.0 / options_.rate_hz);
    window_ = SecToNs(options_.event_window_s);
  }
  std::string name() const override { return "gt"; }
  bool uses_ground_truth() const override { return true; }
  double recent_window_s() const override { return options_.event_window_s; }
  YAML::Node ToYaml() const override { return options_.ToYaml(); }

  Status Update(const MapInputs& in, SemiDenseMap* map, MapUpdate* update) override {
    *update = MapUpdate();
    const bool due = have_map_ ? in.t_ns - last_map_t_ >= dt_map_ : in.t_ns - in.t_start_ns >= window_;
    if (!due) return Status::Ok();
    const CpuTimer timer;
    GtMapRefresh info;
    EVTRACK_RETURN_IF_ERROR(builder_->Refresh(in.t_ns, *in.recent_left, map, &info));
    update->attempted = true;
    update->replaced = info.replaced;
    update->points = info.candidates;
    update->why_kept = info.why_kept;
    if (info.replaced) have_map_ = true;
    if (have_map_) last_map_t_ = in.t_ns;  // without a map: try again at the next tick
    update->map_ms = timer.ElapsedMs();
    return Status::Ok();
  }

 private:
  GtMapOptions options_;
  std::unique_ptr<DepthSource> depth_;
  std::unique_ptr<GtMapBuilder> builder_;
  int64_t dt_map_ = 0, window_ = 0, last_map_t_ = 0;
  bool have_map_ = false;
};

GtMapOptions ReadGtMapOptions(YamlReader* r) {
  GtMapOptions o;
  if (r) {
    o.Read(*r);
    CheckOrThrow(o, r->file());
  }
  return o;
}

using Registry = NamedRegistry<MapSourceRegistration>;

// The one list of built-in map sources.
void RegisterBuiltinMapSources(Registry* r) {
  r->Register("gt", {"gt_map", [](YamlReader* o) { return ReadGtMapOptions(o).ToYaml(); },
                     [](YamlReader* o, const Sequence& seq) -> std::unique_ptr<MapSource> {
                       return std::make_unique<GtMapSource>(ReadGtMapOptions(o), seq);
                     }});
  r->Register("stereo", StereoMapSourceRegistration());
}

Registry& GetRegistry() {
  static Registry r("map source", RegisterBuiltinMapSources);
  return r;
}

}  // namespace

void RegisterMapSource(const std::string& name, MapSourceRegistration registration) {
  GetRegistry().Register(name, std::move(registration));
}

const MapSourceRegistration* FindMapSource(const std::string& name) { return GetRegistry().Find(name); }

std::unique_ptr<MapSource> CreateMapSource(const std::string& name, YamlReader* options,
                                           const Sequence& seq) {
  const MapSourceRegistration* reg = FindMapSource(name);
  if (!reg) throw Error(GetRegistry().UnknownMessage(name));
  return reg->create(options, seq);
}

std::vector<std::string> MapSourceNames() { return GetRegistry().Names(); }

}  // namespace evtrack
