#pragma once
// MVSEC HDF5 (Zhu et al. 2018) behind the Sequence interface.
//
// PATH = the `<seq>_data.hdf5` file: davis/left/events and davis/right/events,
// N x 4 float64 rows (x, y, t seconds, p = +1 ON / -1 OFF). Stamps are
// rounded to the nearest ns once, here (SecToNs). Read in slices of 64 k rows.
// Ground truth from the sibling `<seq>_gt.hdf5` (or the config's TUM file):
// davis/left/pose (M x 4 x 4, T_world_leftcam) + davis/left/pose_ts (seconds);
// ground-truth depth: davis/left/depth_image_rect (K x H x W, metres, rectified
// left camera of MVSEC's rectification; NaN -> 0 = no surface) +
// davis/left/depth_image_rect_ts.
// Calibration: the dataset config (configs/datasets/mvsec.yaml); without one
// the rig has only the 346 x 260 sensor size (name() says uncalibrated).
// Errors name the file and the dataset (and the row for bad values).
#include <memory>
#include <string>

#include "core/io/dataset_config.h"
#include "core/io/sequence.h"

namespace evtrack {

// True for an HDF5 file containing `dataset` (a '/'-separated path).
bool H5FileHasDataset(const std::string& path, const std::string& dataset);
bool IsMvsecFile(const std::string& path);
Status OpenMvsecSequence(const std::string& path, const DatasetConfig& config,
                         std::unique_ptr<Sequence>* out);
// The `_gt` file of a `_data` file ("" if the name has no "_data").
std::string MvsecGroundTruthPath(const std::string& data_path);
void RegisterMvsecFormat();

}  // namespace evtrack
