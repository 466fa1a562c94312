#pragma once
// HDF5 event datasets beyond DSEC / MVSEC, behind the Sequence interface.
//
// TUM-VIE (Klenk et al. 2021): PATH = a "...events_left.h5" with
//   events/{x,y,p,t} (t: int64 microseconds from the sequence start), ms_to_idx,
//   and no t_offset (what tells it from DSEC); the right camera is the same
//   path with its last "left" replaced by "right". Calibration: Basalt's
//   camera-calibration JSON ({"value0": {"T_imu_cam": [{px, py, pz, qx, qy,
//   qz, qw}, ...], "intrinsics": [{"camera_type": "kb4", "intrinsics": {fx,
//   fy, cx, cy, k1..k4}}, ...], "resolution": [[w, h], ...]}}, cameras 2 and
//   3 = left / right event camera; kb4 = equidistant), given as the dataset
//   config's calibration.file (*.json), else the only camera-calibration*.json
//   next to the file or in its parent folder. Ground truth: the config's TUM
//   file (groundtruth.file, with time_offset_s / T_gt_leftcam).
// M3ED (Chaney et al. 2023): PATH = a "..._data.h5" with
//   prophesee/{left,right}/{x,y,t,p} (t: microseconds), ms_map_idx, usually
//   LZF-compressed (filter 32000, registered by evtrack: core/io/h5_filters.h),
//   and the calibration inside: prophesee/<side>/calib/{intrinsics [fx fy cx
//   cy], distortion_model (radtan | equidistant), distortion_coeffs,
//   resolution [w h], T_to_prophesee_left (4 x 4: left camera -> this one)}.
//   Ground truth lives in its own file (..._pose_gt.h5): give it as a TUM
//   file with groundtruth.file.
// Both: raw (distorted) pixels, rectification computed from the calibration;
// a dataset whose compression filter HDF5 cannot load is an error naming the
// filter and the Debian package that provides it. configs/datasets/tumvie.yaml
// and m3ed.yaml hold the defaults.
#include <memory>
#include <string>
#include <vector>

#include "core/io/dataset_config.h"
#include "core/io/h5_events.h"
#include "core/io/sequence.h"

namespace evtrack {

bool IsTumvieFile(const std::string& path);
bool IsM3edFile(const std::string& path);
// Basalt / TUM-VIE calibration JSON -> rig (event cameras 2 and 3).
Status ReadTumvieCalibration(const std::string& path, StereoRig* rig);
// The M3ED calibration stored in the data file.
Status ReadM3edCalibration(const std::string& path, StereoRig* rig);

Status OpenTumvieSequence(const std::string& path, const DatasetConfig& config,
                          std::unique_ptr<Sequence>* out);
Status OpenM3edSequence(const std::string& path, const DatasetConfig& config, std::unique_ptr<Sequence>* out);
// Writes events in other layouts (fixtures, benchmarks): for each camera its
// layout's x, y (u16), t (i64 microseconds: t_ns / 1000), p (u8) datasets,
// chunks of 16384, LZF-compressed if lzf, and layout.ms_to_idx (index of the
// first event with t >= 1000 k us; stamps must lie in 0 .. ~28 h, else an error)
// unless empty. Truncates the file.
struct H5LayoutCamera {
  H5EventLayout layout;
  const EventStream* events = nullptr;
};
Status WriteLayoutH5Events(const std::string& path, const std::vector<H5LayoutCamera>& cameras, bool lzf);
// M3ED's layout of one side (ms index and t_offset unused).
H5EventLayout M3edEventLayout(CameraSide side);

// Registers "tumvie" and "m3ed" (before DSEC: TUM-VIE files also have events/x).
void RegisterEventH5DatasetFormats();

}  // namespace evtrack
