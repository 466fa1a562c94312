#include "apps/common_flags.h"

DEFINE_bool(json, false, "print one JSON object on stdout instead of text");
DEFINE_bool(verbose, false, "more log output (same as --v=1)");
DEFINE_string(out, "", "output folder");
DEFINE_string(sequence, "", "a built-in sequence name (e.g. simu_office_planar) or a path");
DEFINE_string(dataset, "", "dataset config (configs/datasets/X.yaml): topics, calibration, ground truth");
DEFINE_string(config, "", "configuration YAML file");
DEFINE_int64(seed, -1, "random seed (-1: the default of the component)");
DEFINE_double(start, -1, "start time, seconds from the beginning of the sequence (-1: beginning)");
DEFINE_double(end, -1, "end time, seconds from the beginning of the sequence (-1: end)");
DEFINE_double(duration, -1, "length of a built-in sequence in seconds (-1: its default)");
