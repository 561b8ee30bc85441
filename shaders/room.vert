#version 450 core
// The container's floor and walls in the water style: 6 faces, 2 triangles each, world
// positions and outward normals (render/water_renderer.cpp); the near faces are culled, so
// the camera looks through them into the box.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_view_proj;

out vec3 v_world;
out vec3 v_normal;

void main() {
  v_world = a_position;
  v_normal = a_normal;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
