// The list of sequence formats, in detection order. Each format module adds
// one Register...() call here (declared in its own header).
#include "core/io/sequence.h"

namespace evtrack {

void RegisterAllSequenceFormats() {
}

}  // namespace evtrack
