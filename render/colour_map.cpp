#include "render/colour_map.h"

#include <algorithm>
#include <cmath>

namespace dfpbf::render {

const std::array<Rgb, kColourStops>& colour_stops() {
  static const std::array<Rgb, kColourStops> stops{{
      {0.10f, 0.25f, 0.95f},   // blue: at rest
      {0.05f, 0.85f, 0.90f},   // cyan
      {0.98f, 0.90f, 0.10f},   // yellow
      {0.90f, 0.10f, 0.05f},   // red: speed_max and above
  }};
  return stops;
}

float colour_map_position(float speed, float speed_min, float speed_max) {
  const float span = speed_max - speed_min;
  if (!(span > 0.0f) || !(speed > speed_min)) return 0.0f;
  return std::sqrt(std::min((speed - speed_min) / span, 1.0f));
}

Rgb speed_colour(float speed, float speed_min, float speed_max) {
  const auto& s = colour_stops();
  const float u = colour_map_position(speed, speed_min, speed_max) * (kColourStops - 1);
  const int i = std::min(static_cast<int>(u), kColourStops - 2);
  const float f = u - static_cast<float>(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = s[i][k] + (s[i + 1][k] - s[i][k]) * f;
  return c;
}

}  // namespace dfpbf::render
