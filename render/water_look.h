// What the water style looks like (render.style = "water"; docs/rendering.md): the sizes of
// its screen-space passes relative to the particle, and its colours. One place, so that the
// shaders (shaders/water_*.frag, sky, room) and the tests see the same values.
#pragma once

#include "render/colour_map.h"

#include <array>

namespace dfpbf::render {

struct WaterLook {
  // The spheres of the depth and thickness passes, in particle radii. Particles of radius r sit
  // 2r apart, so spheres of r only touch; 1.5 r closes a resting lattice into one sheet with
  // dimples of at most 1.0 r (between four spheres), which the smoothing then flattens.
  float sphere_scale = 1.5f;
  // The depth filter: spatial radius and depth range in particle radii, the largest radius in
  // pixels (its cost grows with it), and the number of across-then-down sweeps.
  float filter_radius = 4.0f;
  float depth_range = 2.5f;
  int max_filter_pixels = 12;
  int filter_passes = 2;
  // Absorption sigma (1/m, red green blue) and the colour deep water tends to: sea water
  // loses red first, so a metre of it looks blue-green.
  std::array<float, 3> absorption{4.5f, 1.3f, 0.9f};
  Rgb sea_colour{0.02f, 0.16f, 0.22f};
  // How far refraction displaces what lies behind (uv per unit normal and metre of water).
  float refraction = 0.04f;
  // The sky and the sun (world space, z up).
  Rgb sky_zenith{0.25f, 0.45f, 0.75f};
  Rgb sky_horizon{0.78f, 0.85f, 0.92f};
  Rgb ground{0.30f, 0.30f, 0.28f};
  std::array<float, 3> sun_direction{-0.35f, -0.45f, 0.82f};  // towards the sun; normalized where used
  // The container's tiles.
  Rgb tile_light{0.86f, 0.84f, 0.78f};
  Rgb tile_dark{0.70f, 0.68f, 0.63f};
};

}  // namespace dfpbf::render
