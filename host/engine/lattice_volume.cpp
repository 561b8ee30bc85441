#include "engine/lattice_volume.h"

#include <cmath>

namespace dfpbf {

float lattice_fluid_volume(const SphKernel& kernel, float spacing) {
  const int reach = static_cast<int>(std::ceil(kernel.h / spacing)) + 1;
  double sum = 0.0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k) {
        const float r2 = spacing * spacing * static_cast<float>(i * i + j * j + k * k);
        sum += kernel.w(r2);
      }
  return static_cast<float>(1.0 / sum);
}

float lattice_constraint_denominator(const SphKernel& kernel, float spacing, float fluid_volume) {
  const int reach = static_cast<int>(std::ceil(kernel.h / spacing)) + 1;
  double sum = 0.0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k) {
        const Vec3 x{spacing * i, spacing * j, spacing * k};
        const Vec3 g = fluid_volume * kernel.grad(x, length_squared(x));
        sum += length_squared(g);
      }
  return static_cast<float>(sum);
}

float calibrated_boundary_volume_scale(const SphKernel& kernel, float fluid_spacing, float boundary_spacing,
                                       float fluid_volume) {
  const float s = fluid_spacing, b = boundary_spacing;
  // The wall: points (i b, j b, 0); its particles' plain Akinci volume from the sum at the origin.
  const int wall_reach = static_cast<int>(std::ceil(kernel.h / b)) + 1;
  double wall_self = 0.0;
  for (int i = -wall_reach; i <= wall_reach; ++i)
    for (int j = -wall_reach; j <= wall_reach; ++j)
      wall_self += kernel.w(b * b * static_cast<float>(i * i + j * j));
  const double plain_volume = 1.0 / wall_self;
  // The test particle at (0, 0, s) above the wall point at the origin; the fluid lattice fills z >= s.
  const Vec3 p{0.0f, 0.0f, s};
  double wall = 0.0;
  for (int i = -wall_reach; i <= wall_reach; ++i)
    for (int j = -wall_reach; j <= wall_reach; ++j)
      wall += plain_volume * kernel.w(length_squared(p - Vec3{b * i, b * j, 0.0f}));
  const int reach = static_cast<int>(std::ceil(kernel.h / s)) + 1;
  double fluid = 0.0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = 0; k <= reach; ++k)
        fluid += fluid_volume * kernel.w(length_squared(p - Vec3{s * i, s * j, s * (1 + k)}));
  return static_cast<float>((1.0 - fluid) / wall);
}

}  // namespace dfpbf
