#version 450 core
// One triangle that covers the whole viewport (no vertex buffer: gl_VertexID 0, 1, 2), for the
// screen-space passes of the water style (render/water_renderer.cpp). v_uv runs over [0, 1]
// across the frame.
out vec2 v_uv;

void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  v_uv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
