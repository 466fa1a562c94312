#include "solvers/mapping/depth_fusion.h"

#include <algorithm>
#include <cmath>

namespace evtrack {

StudentTBelief FuseStudentT(const StudentTBelief& a, const StudentTBelief& b) {
  const double nu = std::min(a.nu, b.nu);
  const double s = a.scale2 + b.scale2;
  StudentTBelief out;
  out.mean = (b.scale2 * a.mean + a.scale2 * b.mean) / s;
  const double d = a.mean - b.mean;
  out.scale2 = (nu + d * d / s) / (nu + 1.0) * (a.scale2 * b.scale2) / s;
  out.nu = nu + 1.0;
  return out;
}

bool StudentTCompatible(double mean_a, double var_a, double mean_b, double var_b) {
  const double d = std::abs(mean_a - mean_b);
  return d < 2.0 * std::sqrt(var_a) || d < 2.0 * std::sqrt(var_b);
}

StudentTBelief BeliefFromVariance(double mean, double variance, double nu) {
  StudentTBelief b;
  b.mean = mean;
  b.nu = nu;
  b.scale2 = variance * (nu - 2.0) / nu;
  return b;
}

DepthFrame::DepthFrame(const PinholeCamera& cam, const SE3& T_world_ref)
    : cam_(cam),
      T_world_ref_(T_world_ref),
      T_ref_world_(T_world_ref.inverse()),
      index_(static_cast<size_t>(cam.width) * cam.height, -1) {}

bool DepthFrame::Propagate(const DepthEstimate& e, DepthEstimate* out) const {
  const double rho = e.belief.mean;
  if (!(rho > 0.0)) return false;
  const Eigen::Vector3d m((e.x.x() - cam_.cx) / cam_.fx, (e.x.y() - cam_.cy) / cam_.fy, 1.0);
  const SE3 T_ref_view = T_ref_world_ * e.T_world_view;
  const Eigen::Matrix3d R = T_ref_view.rotation();
  const Eigen::Vector3d& t = T_ref_view.translation();
  const Eigen::Vector3d p = R * (m / rho) + t;
  if (!(p.z() > 1e-3)) return false;
  const double u = cam_.fx * p.x() / p.z() + cam_.cx, v = cam_.fy * p.y() / p.z() + cam_.cy;
  if (!(u >= 0.0 && v >= 0.0 && u < cam_.width && v < cam_.height)) return false;
  const double r3m = R.row(2).dot(m);
  const double den = r3m + t.z() * rho;
  const double J = r3m / (den * den);
  *out = e;
  out->x = Eigen::Vector2d(u, v);
  out->belief.mean = 1.0 / p.z();
  out->belief.scale2 = J * J * e.belief.scale2;
  out->T_world_view = T_world_ref_;
  return true;
}

DepthEstimate* DepthFrame::At(int col, int row) {
  const int32_t k = index_[static_cast<size_t>(row) * cam_.width + col];
  return k < 0 ? nullptr : &points_[k];
}

void DepthFrame::Set(int col, int row, const DepthEstimate& e) {
  int32_t& k = index_[static_cast<size_t>(row) * cam_.width + col];
  DepthEstimate c = e;
  c.x = Eigen::Vector2d(col, row);
  c.T_world_view = T_world_ref_;
  if (k < 0) {
    k = static_cast<int32_t>(points_.size());
    points_.push_back(c);
  } else {
    points_[k] = c;
  }
}

int DepthFrame::Fuse(const DepthEstimate& e, int fusion_radius) {
  DepthEstimate prop;
  if (!Propagate(e, &prop)) return 0;
  int c0, c1, r0, r1;
  if (fusion_radius <= 0) {
    c0 = static_cast<int>(std::floor(prop.x.x()));
    r0 = static_cast<int>(std::floor(prop.x.y()));
    c1 = c0 + 1;
    r1 = r0 + 1;
  } else {
    const int c = static_cast<int>(std::lround(prop.x.x())), r = static_cast<int>(std::lround(prop.x.y()));
    c0 = c - fusion_radius;
    c1 = c + fusion_radius;
    r0 = r - fusion_radius;
    r1 = r + fusion_radius;
  }
  int fused = 0;
  const double var = prop.variance();
  for (int row = r0; row <= r1; ++row) {
    for (int col = c0; col <= c1; ++col) {
      if (col < 0 || row < 0 || col >= cam_.width || row >= cam_.height) continue;
      DepthEstimate* cur = At(col, row);
      if (cur == nullptr) {
        Set(col, row, prop);
        continue;
      }
      const double cur_var = cur->variance();
      if (StudentTCompatible(prop.belief.mean, var, cur->belief.mean, cur_var)) {
        cur->belief = FuseStudentT(cur->belief, prop.belief);
        cur->age += 1;
        cur->cost = std::min(cur->cost, prop.cost);
        ++fused;
      } else {
        if (cur->belief.mean - 2.0 * std::sqrt(cur_var) > prop.belief.mean) continue;  // occluded
        if (var < cur_var && prop.cost < cur->cost) Set(col, row, prop);
      }
    }
  }
  return fused;
}

void DepthFrame::InsertNaive(const DepthEstimate& e) {
  DepthEstimate prop;
  if (!Propagate(e, &prop)) return;
  const int c0 = static_cast<int>(std::floor(prop.x.x())), r0 = static_cast<int>(std::floor(prop.x.y()));
  for (int row = r0; row <= r0 + 1; ++row) {
    for (int col = c0; col <= c0 + 1; ++col) {
      if (col < 0 || row < 0 || col >= cam_.width || row >= cam_.height) continue;
      DepthEstimate* cur = At(col, row);
      if (cur == nullptr) {
        Set(col, row, prop);
      } else if (!(cur->belief.mean > prop.belief.mean) && prop.cost < cur->cost) {
        Set(col, row, prop);
      }
    }
  }
}

void DepthFrame::Clean(double max_variance, int min_age, double inv_min, double inv_max) {
  std::vector<DepthEstimate> kept;
  kept.reserve(points_.size());
  std::fill(index_.begin(), index_.end(), -1);
  for (const DepthEstimate& e : points_) {
    const double rho = e.belief.mean;
    if (!(e.variance() <= max_variance && e.age >= min_age && rho >= inv_min && rho <= inv_max)) continue;
    index_[static_cast<size_t>(std::lround(e.x.y())) * cam_.width + std::lround(e.x.x())] =
        static_cast<int32_t>(kept.size());
    kept.push_back(e);
  }
  points_.swap(kept);
}

void DepthFrame::Regularize(int radius, int min_neighbours, int min_close) {
  // Structure of arrays, sigma computed once per point (not per pair).
  const size_t n = points_.size();
  std::vector<double> mean(n), s2(n), nu(n), sigma(n);
  for (size_t i = 0; i < n; ++i) {
    mean[i] = points_[i].belief.mean;
    s2[i] = points_[i].belief.scale2;
    nu[i] = points_[i].belief.nu;
    sigma[i] = std::sqrt(points_[i].variance());
  }
  std::vector<DepthEstimate> out;
  out.reserve(n);
  std::vector<int32_t> close;
  for (size_t i = 0; i < n; ++i) {
    const DepthEstimate& e = points_[i];
    const int col = static_cast<int>(std::lround(e.x.x())), row = static_cast<int>(std::lround(e.x.y()));
    const int c0 = std::max(0, col - radius), c1 = std::min(cam_.width - 1, col + radius);
    const double mu = mean[i], two_sigma = 2.0 * sigma[i];
    int neighbours = 0;
    close.clear();
    for (int r = std::max(0, row - radius); r <= std::min(cam_.height - 1, row + radius); ++r) {
      const int32_t* idx = &index_[static_cast<size_t>(r) * cam_.width];
      for (int c = c0; c <= c1; ++c) {
        const int32_t k = idx[c];
        if (k < 0) continue;
        ++neighbours;
        const double d = std::abs(mu - mean[k]);
        if (d < two_sigma || d < 2.0 * sigma[k]) close.push_back(k);
      }
    }
    if (neighbours <= min_neighbours || static_cast<int>(close.size()) <= min_close) continue;
    // ESVO's chain over the close neighbours (in scan order): the Student-t
    // update of FuseStudentT but with nu = min(nu_prior, nu_obs), no + 1.
    // One division per step on the dependent chain (1 / (nu + 1) changes
    // only with nu).
    double mu_p = mean[close[0]], s2_p = s2[close[0]], nu_p = nu[close[0]];
    double inv_nu1 = 1.0 / (nu_p + 1.0);
    for (size_t j = 1; j < close.size(); ++j) {
      const int32_t k = close[j];
      if (nu[k] < nu_p) {
        nu_p = nu[k];
        inv_nu1 = 1.0 / (nu_p + 1.0);
      }
      const double inv_s = 1.0 / (s2_p + s2[k]), d = mu_p - mean[k];
      const double mu_new = (s2[k] * mu_p + s2_p * mean[k]) * inv_s;
      s2_p = (nu_p + d * d * inv_s) * inv_nu1 * (s2_p * s2[k]) * inv_s;
      mu_p = mu_new;
    }
    DepthEstimate reg = e;
    reg.belief.mean = mu_p;  // only the mean is regularised (as ESVO)
    out.push_back(reg);
  }
  std::fill(index_.begin(), index_.end(), -1);
  for (size_t i = 0; i < out.size(); ++i)
    index_[static_cast<size_t>(std::lround(out[i].x.y())) * cam_.width + std::lround(out[i].x.x())] =
        static_cast<int32_t>(i);
  points_.swap(out);
}

void DepthFrame::ToMap(int64_t t_ns, SemiDenseMap* map) const {
  map->points.clear();
  map->points.reserve(points_.size());
  for (const DepthEstimate& e : points_) {
    MapPoint mp;
    mp.p_world = T_world_ref_ * cam_.BackProjectInvDepth(e.x, e.belief.mean);
    mp.inv_depth = e.belief.mean;
    mp.inv_depth_var = e.variance();
    map->points.push_back(mp);
  }
  map->T_world_ref = T_world_ref_;
  map->t_ns = t_ns;
}

}  // namespace evtrack
