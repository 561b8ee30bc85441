// The speed colour map: t = sqrt(speed / speed_max) (clamped to [0, 1]) through a
// blue -> cyan -> yellow -> red ramp, so that slow water still shows its variations. The
// point shader evaluates the same ramp from the same stops (uploaded as uniforms).
#pragma once

#include <array>

namespace dfpbf::render {

using Rgb = std::array<float, 3>;

constexpr int kColourStops = 4;
// Stop i sits at t = i / (kColourStops - 1).
const std::array<Rgb, kColourStops>& colour_stops();

// The ramp position of a speed: sqrt(clamp(speed / speed_max, 0, 1)); 0 when speed_max <= 0.
float colour_map_position(float speed, float speed_max);
// The colour of a speed (linear RGB in [0, 1]).
Rgb speed_colour(float speed, float speed_max);

// The frame's background and the container's edge colour.
constexpr Rgb kBackground{0.08f, 0.09f, 0.11f};
constexpr Rgb kContainerColour{0.55f, 0.58f, 0.62f};

}  // namespace dfpbf::render
