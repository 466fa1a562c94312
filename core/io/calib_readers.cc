#include "core/io/calib_readers.h"

#include <Eigen/SVD>
#include <cmath>
#include <fstream>

#include "core/io/project_calib.h"

namespace evtrack {

namespace {

bool FlattenNumbers(const YAML::Node& n, std::vector<double>* out, int* rows) {
  if (!n.IsSequence()) return false;
  *rows = 0;
  for (const YAML::Node& e : n) {
    if (e.IsSequence()) {
      ++*rows;
      for (const YAML::Node& v : e) {
        if (!v.IsScalar()) return false;
        try {
          out->push_back(v.as<double>());
        } catch (const YAML::Exception&) {
          return false;
        }
      }
    } else if (e.IsScalar()) {
      try {
        out->push_back(e.as<double>());
      } catch (const YAML::Exception&) {
        return false;
      }
    } else {
      return false;
    }
  }
  return true;
}

// A resolution read from a file; casting a value outside int's range is
// undefined behaviour (found by tests/fuzz), so 1 .. 65535 a side.
Status SetResolution(const std::vector<double>& v, const std::string& where, PinholeCamera* cam) {
  for (double x : v)
    if (!(x >= 1 && x <= 65535))
      return Status::Error(where + ": " + std::to_string(x) + " pixels is outside 1 .. 65535");
  cam->width = static_cast<int>(v[0]);
  cam->height = static_cast<int>(v[1]);
  return Status::Ok();
}

Status ReadNumbers(const YAML::Node& node, const std::string& where, std::vector<double>* out) {
  out->clear();
  int rows = 0;
  const YAML::Node data = node.IsMap() ? node["data"] : node;
  if (!data || !FlattenNumbers(data, out, &rows))
    return Status::Error(where + ": expected a list of numbers (or {rows, cols, data})");
  for (double v : *out)
    if (!std::isfinite(v)) return Status::Error(where + ": non-finite value");
  return Status::Ok();
}

Status ReadTransform(const YAML::Node& node, const std::string& where, SE3* T) {
  std::vector<double> v;
  EVTRACK_RETURN_IF_ERROR(ReadNumbers(node, where, &v));
  if (v.size() != 12 && v.size() != 16)
    return Status::Error(where + ": expected a 3x4 or 4x4 transform, got " + std::to_string(v.size()) +
                         " numbers");
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = v[4 * r + c];
    t[r] = v[4 * r + 3];
  }
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0)
    return Status::Error(where + ": the rotation part is not a rotation matrix");
  *T = SE3(R, t);
  return Status::Ok();
}

template <typename T>
Status Scalar(const YAML::Node& parent, const std::string& key, const std::string& where, T* out) {
  const YAML::Node n = parent[key];
  if (!n) return Status::Error(where + ": key '" + key + "' is missing");
  try {
    *out = n.as<T>();
  } catch (const YAML::Exception&) {
    return Status::Error(where + ": key '" + key + "' has the wrong type");
  }
  return Status::Ok();
}

Status LoadYamlFile(const std::string& path, YAML::Node* root) {
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open calibration file");
  try {
    *root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root->IsMap()) return Status::Error(path + ": expected a YAML map at the top level");
  return Status::Ok();
}

Status SetDistortion(const std::string& model, const std::vector<double>& coeffs, const std::string& where,
                     PinholeCamera* cam) {
  if (!ParseDistortionModel(model == "radial-tangential" ? "radtan" : model, &cam->distortion))
    return Status::Error(where + ": unknown distortion model '" + model + "'");
  cam->coeffs = coeffs;
  if (coeffs.empty()) {
    cam->distortion = DistortionModel::kNone;
    return Status::Ok();
  }
  if (cam->distortion == DistortionModel::kRadTan && coeffs.size() != 4 && coeffs.size() != 5)
    return Status::Error(where + ": radtan/plumb_bob needs 4 or 5 coefficients, got " +
                         std::to_string(coeffs.size()));
  if (cam->distortion == DistortionModel::kEquidistant && coeffs.size() != 4)
    return Status::Error(where + ": equidistant needs 4 coefficients, got " + std::to_string(coeffs.size()));
  bool all_zero = true;
  for (double c : coeffs) all_zero &= c == 0.0;
  if (cam->distortion == DistortionModel::kRadTan && all_zero) {
    cam->distortion = DistortionModel::kNone;
    cam->coeffs.clear();
  }
  return Status::Ok();
}

std::string ReplaceLast(const std::string& s, const std::string& from, const std::string& to) {
  const size_t at = s.rfind(from);
  if (at == std::string::npos) return s;
  return s.substr(0, at) + to + s.substr(at + from.size());
}

// Published rectification matrices carry 6 digits, so they are rotations only
// to ~1e-6: project onto the nearest rotation (SVD) and refuse anything that
// is not close to one.
Status NearestRotation(const Eigen::Matrix3d& M, const std::string& where, Eigen::Matrix3d* R) {
  if (!M.allFinite()) return Status::Error(where + ": non-finite rectification matrix");
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0 || (Q - M).norm() > 1e-3)
    return Status::Error(where + ": the rectification matrix is not a rotation");
  *R = Q;
  return Status::Ok();
}

}  // namespace

Status ReadYamlMatrix(const YAML::Node& node, const std::string& where, int rows, int cols,
                      Eigen::MatrixXd* m) {
  std::vector<double> v;
  EVTRACK_RETURN_IF_ERROR(ReadNumbers(node, where, &v));
  if (static_cast<int>(v.size()) != rows * cols)
    return Status::Error(where + ": expected " + std::to_string(rows) + "x" + std::to_string(cols) + " = " +
                         std::to_string(rows * cols) + " numbers, got " + std::to_string(v.size()));
  m->resize(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) (*m)(r, c) = v[r * cols + c];
  return Status::Ok();
}

Status ParseRosCameraYaml(const YAML::Node& node, const std::string& where, RosCameraCalib* out) {
  if (!node.IsMap()) return Status::Error(where + ": expected a map");
  PinholeCamera& cam = out->camera;
  EVTRACK_RETURN_IF_ERROR(Scalar(node, "image_width", where, &cam.width));
  EVTRACK_RETURN_IF_ERROR(Scalar(node, "image_height", where, &cam.height));
  Eigen::MatrixXd K, R, P;
  if (!node["camera_matrix"]) return Status::Error(where + ": key 'camera_matrix' is missing");
  EVTRACK_RETURN_IF_ERROR(ReadYamlMatrix(node["camera_matrix"], where + ": key 'camera_matrix'", 3, 3, &K));
  cam.fx = K(0, 0);
  cam.fy = K(1, 1);
  cam.cx = K(0, 2);
  cam.cy = K(1, 2);
  std::string model = "plumb_bob";
  if (node["distortion_model"]) EVTRACK_RETURN_IF_ERROR(Scalar(node, "distortion_model", where, &model));
  std::vector<double> d;
  if (node["distortion_coefficients"])
    EVTRACK_RETURN_IF_ERROR(
        ReadNumbers(node["distortion_coefficients"], where + ": key 'distortion_coefficients'", &d));
  EVTRACK_RETURN_IF_ERROR(SetDistortion(model, d, where + ": key 'distortion_model'", &cam));
  if (!node["rectification_matrix"]) return Status::Error(where + ": key 'rectification_matrix' is missing");
  EVTRACK_RETURN_IF_ERROR(
      ReadYamlMatrix(node["rectification_matrix"], where + ": key 'rectification_matrix'", 3, 3, &R));
  if (!node["projection_matrix"]) return Status::Error(where + ": key 'projection_matrix' is missing");
  EVTRACK_RETURN_IF_ERROR(
      ReadYamlMatrix(node["projection_matrix"], where + ": key 'projection_matrix'", 3, 4, &P));
  out->R = R;
  out->P = P;
  if (node["T_right_left"]) {
    EVTRACK_RETURN_IF_ERROR(
        ReadTransform(node["T_right_left"], where + ": key 'T_right_left'", &out->T_right_left));
    out->has_T_right_left = true;
  }
  const Status s = cam.Check();
  if (!s.ok()) return Status::Error(where + ": " + s.message());
  return Status::Ok();
}

Status RigFromRosCameras(const RosCameraCalib& l, const RosCameraCalib& r, const std::string& where,
                         StereoRig* rig) {
  StereoRig out;
  out.left = l.camera;
  out.right = r.camera;
  out.has_right = true;
  EVTRACK_RETURN_IF_ERROR(NearestRotation(l.R, where + ": left", &out.R_rect_left));
  EVTRACK_RETURN_IF_ERROR(NearestRotation(r.R, where + ": right", &out.R_rect_right));
  out.rectified = PinholeCamera();
  out.rectified.width = l.camera.width;
  out.rectified.height = l.camera.height;
  out.rectified.fx = l.P(0, 0);
  out.rectified.fy = l.P(1, 1);
  out.rectified.cx = l.P(0, 2);
  out.rectified.cy = l.P(1, 2);
  if (!(r.P(0, 0) > 0))
    return Status::Error(where + ": right projection matrix has no positive focal length");
  out.baseline_m = -r.P(0, 3) / r.P(0, 0);
  if (l.has_T_right_left) {
    out.T_right_left = l.T_right_left;
  } else if (r.has_T_right_left) {
    out.T_right_left = r.T_right_left;
  } else {
    // p_rectR = p_rectL - (b, 0, 0)  =>  T_right_left = R_R^T [R_L | -(b,0,0)].
    const Eigen::Matrix3d Rrl = out.R_rect_right.transpose() * out.R_rect_left;
    const Eigen::Vector3d t = -out.R_rect_right.transpose() * Eigen::Vector3d(out.baseline_m, 0, 0);
    out.T_right_left = SE3(Rrl, t);
  }
  out.events_rectified = false;
  const Status s = out.Check();
  if (!s.ok()) return Status::Error(where + ": " + s.message());
  *rig = out;
  return Status::Ok();
}

Status ReadEsvoCalib(const std::string& left_yaml, const std::string& right_yaml, StereoRig* rig) {
  YAML::Node ln, rn;
  EVTRACK_RETURN_IF_ERROR(LoadYamlFile(left_yaml, &ln));
  EVTRACK_RETURN_IF_ERROR(LoadYamlFile(right_yaml, &rn));
  RosCameraCalib l, r;
  EVTRACK_RETURN_IF_ERROR(ParseRosCameraYaml(ln, left_yaml, &l));
  EVTRACK_RETURN_IF_ERROR(ParseRosCameraYaml(rn, right_yaml, &r));
  return RigFromRosCameras(l, r, left_yaml, rig);
}

namespace {
Status ParseKalibrCam(const YAML::Node& n, const std::string& path, const std::string& cam_key,
                      PinholeCamera* cam, bool* has_rect, Eigen::Matrix3d* R,
                      Eigen::Matrix<double, 3, 4>* P) {
  auto K = [&](const std::string& key) {
    return path + ": key '" + cam_key + (key.empty() ? "" : "." + key) + "'";
  };
  const std::string where = K("");
  if (!n || !n.IsMap()) return Status::Error(where + " is missing");
  std::vector<double> v;
  if (!n["intrinsics"]) return Status::Error(K("intrinsics") + ": missing");
  EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["intrinsics"], K("intrinsics"), &v));
  if (v.size() != 4) return Status::Error(K("intrinsics") + ": expected [fu, fv, pu, pv]");
  cam->fx = v[0];
  cam->fy = v[1];
  cam->cx = v[2];
  cam->cy = v[3];
  if (!n["resolution"]) return Status::Error(K("resolution") + ": missing");
  EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["resolution"], K("resolution"), &v));
  if (v.size() != 2) return Status::Error(K("resolution") + ": expected [width, height]");
  EVTRACK_RETURN_IF_ERROR(SetResolution(v, K("resolution"), cam));
  std::string model = "radtan";
  if (n["distortion_model"]) EVTRACK_RETURN_IF_ERROR(Scalar(n, "distortion_model", where, &model));
  std::vector<double> d;
  if (n["distortion_coeffs"])
    EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["distortion_coeffs"], K("distortion_coeffs"), &d));
  EVTRACK_RETURN_IF_ERROR(SetDistortion(model, d, K("distortion_model"), cam));
  *has_rect = n["rectification_matrix"] && n["projection_matrix"];
  if (*has_rect) {
    Eigen::MatrixXd m;
    EVTRACK_RETURN_IF_ERROR(ReadYamlMatrix(n["rectification_matrix"], K("rectification_matrix"), 3, 3, &m));
    *R = m;
    EVTRACK_RETURN_IF_ERROR(ReadYamlMatrix(n["projection_matrix"], K("projection_matrix"), 3, 4, &m));
    *P = m;
  }
  const Status s = cam->Check();
  if (!s.ok()) return Status::Error(where + ": " + s.message());
  return Status::Ok();
}
}  // namespace

Status ReadKalibrCamchain(const std::string& path, StereoRig* rig) {
  YAML::Node root;
  EVTRACK_RETURN_IF_ERROR(LoadYamlFile(path, &root));
  RosCameraCalib l, r;
  bool lrect = false, rrect = false;
  EVTRACK_RETURN_IF_ERROR(ParseKalibrCam(root["cam0"], path, "cam0", &l.camera, &lrect, &l.R, &l.P));
  EVTRACK_RETURN_IF_ERROR(ParseKalibrCam(root["cam1"], path, "cam1", &r.camera, &rrect, &r.R, &r.P));
  if (!root["cam1"]["T_cn_cnm1"]) return Status::Error(path + ": key 'cam1.T_cn_cnm1' is missing");
  EVTRACK_RETURN_IF_ERROR(
      ReadTransform(root["cam1"]["T_cn_cnm1"], path + ": key 'cam1.T_cn_cnm1'", &l.T_right_left));
  l.has_T_right_left = true;
  if (lrect && rrect) return RigFromRosCameras(l, r, path, rig);
  StereoRig out;
  out.left = l.camera;
  out.right = r.camera;
  out.T_right_left = l.T_right_left;
  const Status s = out.ComputeRectification();
  if (!s.ok()) return Status::Error(path + ": " + s.message());
  *rig = out;
  return Status::Ok();
}

Status ReadDsecCamToCam(const std::string& path, StereoRig* rig) {
  YAML::Node root;
  EVTRACK_RETURN_IF_ERROR(LoadYamlFile(path, &root));
  const YAML::Node intr = root["intrinsics"], ext = root["extrinsics"];
  if (!intr || !intr.IsMap()) return Status::Error(path + ": key 'intrinsics' is missing");
  if (!ext || !ext.IsMap()) return Status::Error(path + ": key 'extrinsics' is missing");
  auto cam = [&](const std::string& name, PinholeCamera* c, bool distorted) -> Status {
    const std::string where = path + ": key 'intrinsics." + name + "'";
    const YAML::Node n = intr[name];
    if (!n || !n.IsMap()) return Status::Error(where + " is missing");
    std::vector<double> v;
    if (!n["camera_matrix"]) return Status::Error(where + ".camera_matrix is missing");
    EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["camera_matrix"], where + ".camera_matrix", &v));
    if (v.size() != 4) return Status::Error(where + ".camera_matrix: expected [fx, fy, cx, cy]");
    c->fx = v[0];
    c->fy = v[1];
    c->cx = v[2];
    c->cy = v[3];
    if (!n["resolution"]) return Status::Error(where + ".resolution is missing");
    EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["resolution"], where + ".resolution", &v));
    if (v.size() != 2) return Status::Error(where + ".resolution: expected [width, height]");
    EVTRACK_RETURN_IF_ERROR(SetResolution(v, where + ".resolution", c));
    if (distorted) {
      std::string model = "plumb_bob";
      if (n["distortion_model"]) EVTRACK_RETURN_IF_ERROR(Scalar(n, "distortion_model", where, &model));
      std::vector<double> d;
      if (n["distortion_coeffs"])
        EVTRACK_RETURN_IF_ERROR(ReadNumbers(n["distortion_coeffs"], where + ".distortion_coeffs", &d));
      EVTRACK_RETURN_IF_ERROR(SetDistortion(model, d, where + ".distortion_model", c));
    }
    const Status s = c->Check();
    return s.ok() ? s : Status::Error(where + ": " + s.message());
  };
  StereoRig out;
  EVTRACK_RETURN_IF_ERROR(cam("cam0", &out.left, true));
  EVTRACK_RETURN_IF_ERROR(cam("cam3", &out.right, true));
  EVTRACK_RETURN_IF_ERROR(cam("camRect0", &out.rectified, false));
  SE3 T10, T21, T32;
  for (const auto& [key, T] : {std::pair<const char*, SE3*>{"T_10", &T10}, {"T_21", &T21}, {"T_32", &T32}}) {
    if (!ext[key]) return Status::Error(path + ": key 'extrinsics." + key + "' is missing");
    EVTRACK_RETURN_IF_ERROR(ReadTransform(ext[key], path + ": key 'extrinsics." + key + "'", T));
  }
  Eigen::MatrixXd R0, R3;
  if (!ext["R_rect0"] || !ext["R_rect3"])
    return Status::Error(path + ": keys 'extrinsics.R_rect0/R_rect3' are missing");
  EVTRACK_RETURN_IF_ERROR(ReadYamlMatrix(ext["R_rect0"], path + ": key 'extrinsics.R_rect0'", 3, 3, &R0));
  EVTRACK_RETURN_IF_ERROR(ReadYamlMatrix(ext["R_rect3"], path + ": key 'extrinsics.R_rect3'", 3, 3, &R3));
  out.T_right_left = T32 * T21 * T10;
  EVTRACK_RETURN_IF_ERROR(NearestRotation(R0, path + ": key 'extrinsics.R_rect0'", &out.R_rect_left));
  EVTRACK_RETURN_IF_ERROR(NearestRotation(R3, path + ": key 'extrinsics.R_rect3'", &out.R_rect_right));
  out.baseline_m = -(out.R_rect_right * out.T_right_left.translation()).x();
  out.has_right = true;
  out.events_rectified = false;
  const Status s = out.Check();
  if (!s.ok()) return Status::Error(path + ": " + s.message());
  *rig = out;
  return Status::Ok();
}

Status ReadCalibrationFile(const std::string& path, const std::string& format_in, StereoRig* rig) {
  std::string format = format_in;
  if (format.empty()) {
    YAML::Node root;
    EVTRACK_RETURN_IF_ERROR(LoadYamlFile(path, &root));
    if (root["cam0"] && root["cam1"])
      format = "kalibr";
    else if (root["intrinsics"] && root["extrinsics"])
      format = "dsec";
    else if (root["camera_matrix"])
      format = "esvo";
    else if (root["cameras"])
      format = "evtrack";
    else
      return Status::Error(path +
                           ": unrecognised calibration file (expected an ESVO camera YAML, a Kalibr "
                           "camchain, a DSEC cam_to_cam.yaml or the project's calib.yaml)");
  }
  if (format == "kalibr") return ReadKalibrCamchain(path, rig);
  if (format == "dsec") return ReadDsecCamToCam(path, rig);
  if (format == "evtrack") {
    try {
      return ReadProjectCalib(path, rig);
    } catch (const Error& e) {
      return Status::Error(e.what());
    }
  }
  if (format == "esvo") {
    const std::string right = ReplaceLast(path, "left", "right");
    if (right == path)
      return Status::Error(path +
                           ": an ESVO calibration needs left and right files; the path must contain 'left'");
    return ReadEsvoCalib(path, right, rig);
  }
  return Status::Error(path + ": unknown calibration format '" + format + "' (esvo, kalibr, dsec, evtrack)");
}

}  // namespace evtrack
