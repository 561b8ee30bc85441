#version 450 core
// A rigid body's mesh: positions and normals in mesh coordinates, placed by the body's model
// matrix. u_model_view = view * model is rigid with a uniform scale, so its upper 3x3 turns the
// normals too (their length mesh.frag removes): no separate normal matrix.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model_view;
uniform mat4 u_proj;

out vec3 v_position_view;
out vec3 v_normal_view;

void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_position_view = p.xyz;
  v_normal_view = mat3(u_model_view) * a_normal;
  gl_Position = u_proj * p;
}
