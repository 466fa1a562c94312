#pragma once
// DSEC event files (Gehrig et al. 2021) behind the Sequence interface.
//
// PATH = a left `events.h5` (datasets events/{x,y,t,p}, t_offset, ms_to_idx;
// read with core/io/h5_events.h, in slices). The right file: the config's
// dsec.right_events, else PATH with its last "left" replaced by "right" (if
// it exists; otherwise monocular). Calibration: the config's, else the
// sequence's cam_to_cam.yaml found next to the file, in ../calibration/,
// ../../calibration/ or the download layout's ../<seq>_calibration/ (see
// calib_readers.h; cam0 = left, cam3 = right event camera). Event pixels are
// raw (distorted); DSEC's rectify_map.h5 is not needed: rectification comes
// from the calibration. No ground-truth poses unless the config gives a TUM
// file.
//
// DSEC compresses with Blosc (HDF5 filter 32001): EnsureBloscPlugin() adds the
// Debian plugin folder (hdf5-filter-plugin-blosc-serial) to HDF5's plugin
// search path when HDF5_PLUGIN_PATH does not already provide the filter; the
// DSEC opener calls it.
#include <memory>
#include <string>

#include "core/io/dataset_config.h"
#include "core/io/sequence.h"

namespace evtrack {

// True once filter 32001 is available (after adding the plugin folder).
bool EnsureBloscPlugin();
bool IsDsecFile(const std::string& path);
Status OpenDsecSequence(const std::string& path, const DatasetConfig& config, std::unique_ptr<Sequence>* out);
void RegisterDsecFormat();

}  // namespace evtrack
