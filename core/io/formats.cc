// The list of sequence formats, in detection order. Each format module adds
// one Register...() call here (declared in its own header).
#include "core/io/aedat4.h"
#include "core/io/builtin.h"
#include "core/io/dsec.h"
#include "core/io/ecd.h"
#include "core/io/event_h5_datasets.h"
#include "core/io/evtrack_format.h"
#include "core/io/h5_unknown.h"
#include "core/io/mvsec.h"
#include "core/io/prophesee_raw.h"
#include "core/io/rosbag_sequence.h"
#include "core/io/sequence.h"

namespace evtrack {

void RegisterAllSequenceFormats() {
  RegisterBuiltinSequenceFormat();  // built-in names first
  RegisterSequenceFolderFormat();   // the project's folder format
  RegisterEcdFormat();              // Event Camera Dataset folder (events.txt)
  RegisterRosbagFormat();           // .bag (ROS bag v2.0, by its magic)
  RegisterAedat4Format();           // DV .aedat4 (by its magic)
  RegisterPropheseeRawFormat();     // Prophesee .raw (% header, EVT 2.0/2.1/3.0)
  RegisterEventH5DatasetFormats();  // HDF5: M3ED (prophesee/left/x), TUM-VIE (events/x, no t_offset)
  RegisterMvsecFormat();            // HDF5 with davis/left/events
  RegisterDsecFormat();             // HDF5 with events/{x,y,t,p}
  RegisterUnknownHdf5Format();      // any other HDF5 file: an error saying why (truncated, unknown layout)
}

}  // namespace evtrack
