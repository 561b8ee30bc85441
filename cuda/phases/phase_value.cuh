// What a reducing phase returns for one particle: its share of a sum and its candidate for a
// maximum (the launchers of both backends reduce them in a fixed order).
#pragma once

namespace dfpbf {

struct PhaseValue {
  double sum;
  double max;
};

// A lane that stores nothing contributes nothing.
constexpr PhaseValue kNoValue{0.0, -1e300};

}  // namespace dfpbf
