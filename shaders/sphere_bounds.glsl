// The window-space box (pixels: min x, min y, max x, max y) that holds the perspective
// projection of the sphere of view-space centre c and radius r, exactly: per screen axis, the
// two lines through the eye tangent to the sphere's circle in that axis' plane with the view
// direction (Mara & McGuire 2013, "2D polyhedral bounds of a clipped, perspective-projected 3D
// sphere"). A sphere off the axis projects to an ellipse longer than its on-axis disc (by up
// to 1 / cos^2 of the angle), so a box from the distance alone clips it near the frame's
// corners. Unbounded sides (a tangent at or past 90 degrees, or a sphere that reaches the
// eye's plane) come back as +-1e30. For the symmetric projections of render/camera_matrices.h.
// Included by the shaders that use it (render/water_renderer.cpp's with_include).
vec4 sphere_pixel_bounds(vec3 c, float r, mat4 proj, vec2 viewport) {
  float depth = -c.z;
  if (depth <= r) return vec4(-1e30, -1e30, 1e30, 1e30);
  vec4 box;
  for (int k = 0; k < 2; ++k) {
    float ta = c[k] / depth;                           // tan of the centre's angle
    float tb = r / sqrt(c[k] * c[k] + depth * depth - r * r);  // tan of the tangent's half-angle
    float den_hi = 1.0 - ta * tb, den_lo = 1.0 + ta * tb;
    float hi = den_hi > 1e-6 ? (ta + tb) / den_hi : 1e30;
    float lo = den_lo > 1e-6 ? (ta - tb) / den_lo : -1e30;
    float scale = proj[k][k] * 0.5 * viewport[k];  // tan to pixels from the frame's centre
    box[k] = lo <= -1e29 ? -1e30 : 0.5 * viewport[k] + lo * scale;
    box[k + 2] = hi >= 1e29 ? 1e30 : 0.5 * viewport[k] + hi * scale;
  }
  return box;
}
