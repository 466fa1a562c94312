#pragma once
// Flags shared by several subcommands (defined once in common_flags.cc).
#include <gflags/gflags.h>

DECLARE_bool(json);
DECLARE_bool(verbose);
DECLARE_string(out);
DECLARE_string(sequence);
DECLARE_string(dataset);
DECLARE_string(config);
DECLARE_int64(seed);
DECLARE_double(start);
DECLARE_double(end);
DECLARE_double(duration);
