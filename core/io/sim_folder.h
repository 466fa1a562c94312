#pragma once
// Writing a simulated sequence in the project's folder format: the bridge
// between core/sim (which knows no file format) and core/io's writer.
#include <string>

#include "core/sim/simulator.h"
#include "core/status.h"

namespace evtrack {
namespace sim {

// Simulates `spec` with `options` (options.seed drives scene, motion and
// events) and writes the project's sequence folder `dir` (evtrack_format.h),
// with the simulator parameters under `source:` in sequence.yaml.
Status SimulateToFolder(const std::string& name, const SimulationSpec& spec, const SimulatorOptions& options,
                        const std::string& dir, SimulationSummary* summary);

}  // namespace sim
}  // namespace evtrack
