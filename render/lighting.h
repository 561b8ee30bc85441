// The one light of every frame, shared by the particle sprites (shaders/points.frag) and the
// meshes (shaders/mesh.frag), both of which take it as the uniform u_light, so that a body's
// mesh and the particles beside it are lit by the same lamp.
#pragma once

#include <array>

namespace dfpbf::render {

// The direction towards the light in view space (x right, y up, z towards the viewer; the
// shaders normalize it): fixed to the camera, so that whatever the camera looks at is lit from
// the front, from above and a little from the left.
constexpr std::array<float, 3> kLightTowardsView{-0.3f, 0.4f, 1.0f};

}  // namespace dfpbf::render
