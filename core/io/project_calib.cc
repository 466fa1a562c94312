#include "core/io/project_calib.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config.h"

namespace evtrack {
namespace {

void EmitVector(YAML::Emitter& e, const std::string& key, const double* v, int n) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) e << v[i];
  e << YAML::EndSeq;
}

void EmitCamera(YAML::Emitter& e, const std::string& name, const PinholeCamera& cam, const Eigen::Matrix3d& R,
                const Eigen::Matrix<double, 3, 4>& P) {
  e << YAML::Key << name << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq << cam.width << cam.height
    << YAML::EndSeq;
  const double k[4] = {cam.fx, cam.fy, cam.cx, cam.cy};
  EmitVector(e, "intrinsics", k, 4);
  e << YAML::Key << "distortion_model" << YAML::Value << DistortionModelName(cam.distortion);
  EmitVector(e, "distortion_coeffs", cam.coeffs.data(), static_cast<int>(cam.coeffs.size()));
  double r[9], p[12];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = R(i, j);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) p[4 * i + j] = P(i, j);
  EmitVector(e, "R_rect", r, 9);
  EmitVector(e, "P_rect", p, 12);
  e << YAML::EndMap;
}

Eigen::Matrix<double, 3, 4> RectifiedP(const PinholeCamera& rect, double tx) {
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P.block<3, 3>(0, 0) = rect.K();
  P(0, 3) = tx;
  return P;
}

void ReadCamera(YamlReader r, const std::string& side, PinholeCamera* cam, Eigen::Matrix3d* R,
                Eigen::Matrix<double, 3, 4>* P) {
  std::vector<int> res;
  std::vector<double> k, coeffs, rv, pv;
  std::string model = "none";
  r.GetRequired("resolution", &res);
  r.GetRequired("intrinsics", &k);
  r.Get("distortion_model", &model);
  r.Get("distortion_coeffs", &coeffs);
  r.GetRequired("R_rect", &rv);
  r.GetRequired("P_rect", &pv);
  r.Finish();
  if (res.size() != 2 || res[0] <= 0 || res[1] <= 0 || res[0] > 65535 || res[1] > 65535)
    r.Fail("resolution", "expected [width, height] with positive values");
  if (k.size() != 4 || !(k[0] > 0) || !(k[1] > 0))
    r.Fail("intrinsics", "expected [fx, fy, cx, cy] with fx, fy > 0");
  cam->width = res[0];
  cam->height = res[1];
  cam->fx = k[0];
  cam->fy = k[1];
  cam->cx = k[2];
  cam->cy = k[3];
  if (!ParseDistortionModel(model, &cam->distortion))
    r.Fail("distortion_model", "unknown model '" + model + "' (none, radtan, equidistant)");
  cam->coeffs = coeffs;
  const Status s = cam->Check();
  if (!s.ok()) r.Fail("distortion_coeffs", s.message());
  if (rv.size() != 9) r.Fail("R_rect", "expected 9 values (row-major 3x3)");
  if (pv.size() != 12) r.Fail("P_rect", "expected 12 values (row-major 3x4)");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) (*R)(i, j) = rv[3 * i + j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) (*P)(i, j) = pv[4 * i + j];
  if (((*R).transpose() * (*R) - Eigen::Matrix3d::Identity()).norm() > 1e-6 || (*R).determinant() < 0)
    r.Fail("R_rect", "is not a rotation matrix");
  if (!((*P)(0, 0) > 0) || !((*P)(1, 1) > 0)) r.Fail("P_rect", "needs positive focal lengths");
  (void)side;
}

}  // namespace

std::string ProjectCalibYaml(const StereoRig& rig) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "stereo" << YAML::Value << rig.has_right;
  e << YAML::Key << "events_rectified" << YAML::Value << rig.events_rectified;
  e << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  EmitCamera(e, "left", rig.left, rig.R_rect_left, RectifiedP(rig.rectified, 0.0));
  if (rig.has_right)
    EmitCamera(e, "right", rig.right, rig.R_rect_right,
               RectifiedP(rig.rectified, -rig.rectified.fx * rig.baseline_m));
  e << YAML::EndMap;
  if (rig.has_right) {
    const Eigen::Matrix4d T = rig.T_right_left.matrix();
    double t[16];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) t[4 * i + j] = T(i, j);
    EmitVector(e, "T_right_left", t, 16);
  }
  e << YAML::EndMap;
  return std::string("# evtrack stereo calibration (see core/io/project_calib.h)\n") + e.c_str() + "\n";
}

Status WriteProjectCalib(const std::string& path, const StereoRig& rig) {
  std::ofstream f(path);
  if (!f) return Status::Error(path + ": cannot write (folder missing or not writable?)");
  f << ProjectCalibYaml(rig);
  f.close();
  if (!f) return Status::Error(path + ": write failed (disk full?)");
  return Status::Ok();
}

Status ReadProjectCalib(const std::string& path, StereoRig* out) {
  try {
    YamlReader r = YamlReader::FromFile(path);
    StereoRig rig;
    r.Get("stereo", &rig.has_right);
    r.Get("events_rectified", &rig.events_rectified);
    YamlReader cams = r.Child("cameras");
    if (!cams.Has("left")) cams.Fail("left", "is required but missing");
    Eigen::Matrix<double, 3, 4> P_left, P_right;
    ReadCamera(cams.Child("left"), "left", &rig.left, &rig.R_rect_left, &P_left);
    rig.rectified = PinholeCamera();
    rig.rectified.width = rig.left.width;
    rig.rectified.height = rig.left.height;
    rig.rectified.fx = P_left(0, 0);
    rig.rectified.fy = P_left(1, 1);
    rig.rectified.cx = P_left(0, 2);
    rig.rectified.cy = P_left(1, 2);
    if (rig.has_right) {
      if (!cams.Has("right")) cams.Fail("right", "is required when stereo is true");
      ReadCamera(cams.Child("right"), "right", &rig.right, &rig.R_rect_right, &P_right);
      std::vector<double> t;
      r.GetRequired("T_right_left", &t);
      if (t.size() != 16) r.Fail("T_right_left", "expected 16 values (row-major 4x4)");
      Eigen::Matrix4d T;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) T(i, j) = t[4 * i + j];
      const Eigen::Matrix3d R = T.block<3, 3>(0, 0);
      if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0 ||
          (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        r.Fail("T_right_left", "is not a rigid transform");
      rig.T_right_left = SE3::FromMatrix(T);
      rig.baseline_m = -P_right(0, 3) / P_right(0, 0);
      if (!(rig.baseline_m > 0)) cams.Fail("right.P_rect", "gives a non-positive baseline (-P[3] / P[0])");
    } else {
      cams.Ignore("right");
      r.Ignore("T_right_left");
    }
    cams.Finish();
    r.Finish();
    *out = rig;
  } catch (const Error& e) {
    return Status::Error(e.what());
  } catch (const std::exception& e) {
    return Status::Error(path + ": " + e.what());
  }
  return Status::Ok();
}

}  // namespace evtrack
