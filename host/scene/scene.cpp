// Names and properties of the scene's enums. The names are the ones the scene files use
// (docs/scenes.md), so to_string(x) read back by the loader gives x again.
#include "scene/scene.h"

namespace dfpbf {

const char* to_string(KernelKind k) {
  switch (k) {
    case KernelKind::cubic: return "cubic";
    case KernelKind::poly6_spiky: return "poly6_spiky";
  }
  return "?";
}

const char* to_string(TimeStepMode m) {
  switch (m) {
    case TimeStepMode::fixed: return "fixed";
    case TimeStepMode::cfl: return "cfl";
  }
  return "?";
}

}  // namespace dfpbf
