#include "core/sim/renderer.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace evtrack {
namespace sim {

Renderer::Renderer(const Scene& scene, const PinholeCamera& camera) : scene_(scene), cam_(camera) {
  const int n = cam_.width * cam_.height;
  dir_x_.resize(n);
  dir_y_.resize(n);
  inv_norm_.resize(n);
  for (int y = 0; y < cam_.height; ++y)
    for (int x = 0; x < cam_.width; ++x) {
      const int i = y * cam_.width + x;
      dir_x_[i] = static_cast<float>((x - cam_.cx) / cam_.fx);
      dir_y_[i] = static_cast<float>((y - cam_.cy) / cam_.fy);
      inv_norm_[i] = 1.0f / std::sqrt(dir_x_[i] * dir_x_[i] + dir_y_[i] * dir_y_[i] + 1.0f);
    }
}

namespace {
// log2 to within 0.09, continuous and monotonic (exponent + linear mantissa):
// enough to pick mip levels.
inline float ApproxLog2(float x) {
  uint32_t b;
  std::memcpy(&b, &x, 4);
  const float e = static_cast<float>(static_cast<int>((b >> 23) & 255) - 127);
  b = (b & 0x7FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &b, 4);
  return e + (m - 1.0f);
}
// A quad expressed in the camera frame for one frame.
struct CamQuad {
  float nx, ny, nz, num;  // plane n.p = num (n unit, camera frame); ray s = num / (n.d)
  float ox, oy, oz;       // quad origin (camera frame)
  float ux, uy, uz, vx, vy, vz;
  float su, sv, tpm, u0, v0;
  const MipTexture* tex;
};
}  // namespace

void Renderer::Render(const SE3& T_world_cam, float* intensity, float* depth_m) const {
  const Eigen::Matrix3d Rt = T_world_cam.rotation().transpose();
  const Eigen::Vector3d c = T_world_cam.translation();
  std::vector<CamQuad> quads;
  quads.reserve(scene_.quads.size());
  for (const Quad& q : scene_.quads) {
    const Eigen::Vector3d n = Rt * q.normal(), o = Rt * (q.origin - c), u = Rt * q.axis_u, v = Rt * q.axis_v;
    CamQuad cq;
    cq.nx = float(n.x());
    cq.ny = float(n.y());
    cq.nz = float(n.z());
    cq.num = float(n.dot(o));
    cq.ox = float(o.x());
    cq.oy = float(o.y());
    cq.oz = float(o.z());
    cq.ux = float(u.x());
    cq.uy = float(u.y());
    cq.uz = float(u.z());
    cq.vx = float(v.x());
    cq.vy = float(v.y());
    cq.vz = float(v.z());
    cq.su = float(q.size_u);
    cq.sv = float(q.size_v);
    cq.tpm = float(q.texels_per_m);
    cq.u0 = float(q.tex_u0);
    cq.v0 = float(q.tex_v0);
    cq.tex = scene_.textures[q.texture].get();
    quads.push_back(cq);
  }
  const float inv_f = static_cast<float>(2.0 / (cam_.fx + cam_.fy));
  const int n = cam_.width * cam_.height;
  for (int i = 0; i < n; ++i) {
    const float dx = dir_x_[i], dy = dir_y_[i];
    float best = std::numeric_limits<float>::infinity();
    float value = scene_.background;
    const CamQuad* hit = nullptr;
    float hu = 0, hv = 0, hden = 1;
    for (const CamQuad& q : quads) {
      const float den = q.nx * dx + q.ny * dy + q.nz;
      if (std::abs(den) < 1e-9f) continue;
      const float s = q.num / den;
      if (!(s > 1e-6f) || s >= best) continue;
      const float px = s * dx - q.ox, py = s * dy - q.oy, pz = s - q.oz;
      const float u = px * q.ux + py * q.uy + pz * q.uz;
      const float v = px * q.vx + py * q.vy + pz * q.vz;
      if (u < 0 || v < 0 || u > q.su || v > q.sv) continue;
      best = s;
      hit = &q;
      hu = u;
      hv = v;
      hden = den;
    }
    if (hit) {
      // Footprint of the pixel on the surface (metres): range / (f |d|) across
      // the ray, stretched by 1/cos(incidence) along one axis (geometric mean).
      const float cos_inc = std::abs(hden) * inv_norm_[i];
      const float footprint = best * inv_f * inv_norm_[i] / std::sqrt(std::max(cos_inc, 0.05f));
      const float texels = footprint * hit->tpm;
      const float lod = texels > 1.0f ? ApproxLog2(texels) : 0.0f;
      value = hit->tex->Sample(hit->u0 + hu * hit->tpm, hit->v0 + hv * hit->tpm, lod);
    }
    if (intensity) intensity[i] = value;
    if (depth_m) depth_m[i] = hit ? best : 0.0f;
  }
}

double Renderer::DepthAt(const SE3& T_world_cam, double x, double y) const {
  const Eigen::Vector3d d_cam((x - cam_.cx) / cam_.fx, (y - cam_.cy) / cam_.fy, 1.0);
  double s = 0;
  int q = -1;
  if (!scene_.Intersect(T_world_cam.translation(), T_world_cam.rotation() * d_cam, &s, &q)) return 0.0;
  return s;  // d_cam.z = 1, so the ray parameter is the depth
}

}  // namespace sim
}  // namespace evtrack
