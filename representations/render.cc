#include "representations/render.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/time.h"
#include "representations/png_export.h"
#include "representations/representation.h"

namespace evtrack {

bool RenderRequest::Check(std::string* why) const {
  if (rep.empty()) {
    *why = "no representation given";
    return false;
  }
  if (!std::isfinite(t_s) || t_s < 0) {
    *why = "t must be a time >= 0 in seconds from the start of the sequence, got " + std::to_string(t_s);
    return false;
  }
  if (out_dir.empty()) {
    *why = "no output folder given";
    return false;
  }
  if (!(std::isfinite(chunk_s) && chunk_s > 0)) {
    *why = "chunk_s must be > 0";
    return false;
  }
  return true;
}

std::string FormatRenderTime(double t_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", t_s);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

Status RenderAt(const Sequence& seq, const RenderRequest& req, RenderResult* result) {
  std::string why;
  if (!req.Check(&why)) return Status::Error("render: " + why);
  const int64_t t_ns = seq.t_begin_ns() + SecToNs(req.t_s);
  if (t_ns > seq.t_end_ns())
    return Status::Error(seq.path() + ": t = " + FormatRenderTime(req.t_s) +
                         " s is after the end of the sequence (" +
                         FormatRenderTime(NsToSec(seq.t_end_ns() - seq.t_begin_ns())) + " s long)");
  std::unique_ptr<Representation> rep;
  try {
    rep = CreateRepresentation(req.rep, req.rep_options, seq.rig(), req.side);
  } catch (const Error& e) {
    return Status::Error(e.what());
  }
  std::unique_ptr<EventSource> src;
  EVTRACK_RETURN_IF_ERROR(seq.OpenEvents(req.side, &src));
  EventStream chunk;
  const int64_t step = std::max<int64_t>(1, SecToNs(req.chunk_s));
  uint64_t read = 0;
  // ReadUntil delivers t < t_end: go one ns past t_ns to include t == t_ns.
  for (int64_t t = seq.t_begin_ns(); t <= t_ns && !src->Done();) {
    t = std::min(t + step, t_ns + 1);
    chunk.Clear();
    EVTRACK_RETURN_IF_ERROR(src->ReadUntil(t, &chunk));
    rep->AddEvents(chunk.All());
    read += chunk.size();
    if (t == t_ns + 1) break;
  }
  std::error_code ec;
  std::filesystem::create_directories(req.out_dir, ec);
  if (ec) return Status::Error(req.out_dir + ": cannot create folder: " + ec.message());
  const std::string base = req.out_dir + "/" + rep->name() + "_" + FormatRenderTime(req.t_s);
  const std::vector<float> positive = rep->BuildPositive(t_ns);
  const std::shared_ptr<const TrackingImage> img = rep->Build(t_ns);
  RenderResult r;
  r.positive_png = base + ".png";
  r.negative_png = base + "_negative.png";
  r.width = img->width();
  r.height = img->height();
  r.t_ns = t_ns;
  r.stamp_ns = img->t_ns();
  r.events_read = read;
  EVTRACK_RETURN_IF_ERROR(WritePng(r.positive_png, rep->width(), rep->height(), positive));
  EVTRACK_RETURN_IF_ERROR(WritePng(r.negative_png, img->width(), img->height(), img->values()));
  *result = r;
  return Status::Ok();
}

}  // namespace evtrack
