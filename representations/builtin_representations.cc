// The one list of built-in representations: a new one is one line here.
#include "representations/event_map.h"
#include "representations/representation.h"
#include "representations/time_surface.h"

namespace evtrack {

void RegisterBuiltinRepresentations() {
  RegisterRepresentation("ts", &TimeSurface::Create);
  RegisterRepresentation("em", &EventMap::Create);
}

}  // namespace evtrack
