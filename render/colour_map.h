// The speed colour map: t = sqrt((speed - speed_min) / (speed_max - speed_min)) (clamped to
// [0, 1]) through a blue -> cyan -> yellow -> red ramp, so that slow water still shows its
// variations. The point shader evaluates the same ramp from the same stops (uploaded as
// uniforms). The two-argument forms have speed_min = 0.
#pragma once

#include <array>

namespace dfpbf::render {

using Rgb = std::array<float, 3>;

constexpr int kColourStops = 4;
// Stop i sits at t = i / (kColourStops - 1).
const std::array<Rgb, kColourStops>& colour_stops();

// The ramp position of a speed: sqrt(clamp((speed - speed_min) / (speed_max - speed_min), 0, 1));
// 0 when speed_max <= speed_min.
float colour_map_position(float speed, float speed_min, float speed_max);
inline float colour_map_position(float speed, float speed_max) { return colour_map_position(speed, 0.0f, speed_max); }
// The colour of a speed (linear RGB in [0, 1]).
Rgb speed_colour(float speed, float speed_min, float speed_max);
inline Rgb speed_colour(float speed, float speed_max) { return speed_colour(speed, 0.0f, speed_max); }

// The frame's background and the container's edge colour.
constexpr Rgb kBackground{0.08f, 0.09f, 0.11f};
constexpr Rgb kContainerColour{0.55f, 0.58f, 0.62f};
// Body particles (boundary samples, rigid bodies as their particles): one colour, off the ramp.
constexpr Rgb kBodyColour{0.72f, 0.66f, 0.58f};

}  // namespace dfpbf::render
