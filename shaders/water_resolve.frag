#version 450 core
// After the compute splat (water_splat.comp): its integer images into the targets the sprite
// passes fill, so that smoothing and shading see the same inputs either way. A pixel with water
// gets its view-space depth and speed (the depth pass's RG32F), its thickness in metres, and
// the hit's window depth in the background's depth buffer (as the depth pass writes it); a
// pixel without fails the depth test (depth 1 against GL_LESS) and keeps what was cleared, so
// its thickness stays 0 where the sprite pass would have summed spheres hidden by the background.
in vec2 v_uv;

uniform usampler2D u_depth_bits;
uniform usampler2D u_thickness_fixed;
uniform usampler2D u_speed_bits;
uniform mat4 u_proj;
uniform float u_no_water;
uniform float u_thickness_scale;
uniform bool u_speed_on;          // u_speed_bits was filled (render.water_speed_tint)

layout(location = 0) out vec2 frag_depth_speed;
layout(location = 1) out float frag_thickness;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  float z = uintBitsToFloat(texelFetch(u_depth_bits, px, 0).r);
  frag_thickness = float(texelFetch(u_thickness_fixed, px, 0).r) / u_thickness_scale;
  if (!(z < u_no_water)) {
    frag_depth_speed = vec2(z, 0.0);
    gl_FragDepth = 1.0;
    return;
  }
  frag_depth_speed = vec2(z, u_speed_on ? uintBitsToFloat(texelFetch(u_speed_bits, px, 0).r) : 0.0);
  // The window depth of view depth z: the projection's z row over its w row at (0, 0, -z).
  vec4 clip = u_proj * vec4(0.0, 0.0, -z, 1.0);
  gl_FragDepth = clip.z / clip.w * 0.5 + 0.5;
}
