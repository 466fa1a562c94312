// The list of sequence formats, in detection order. Each format module adds
// one Register...() call here (declared in its own header).
#include "core/io/builtin.h"
#include "core/io/evtrack_format.h"
#include "core/io/sequence.h"

namespace evtrack {

void RegisterAllSequenceFormats() {
  RegisterBuiltinSequenceFormat();  // built-in names first
  RegisterSequenceFolderFormat();   // the project's folder format
}

}  // namespace evtrack
