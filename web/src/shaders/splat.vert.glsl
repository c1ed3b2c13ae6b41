#version 300 es
// One quad per particle (instanced), covering the kernel's support.
layout(location = 0) in vec2 a_corner;   // unit quad corner, [-1, 1]²
layout(location = 1) in vec2 a_position; // per instance: particle position, m
layout(location = 2) in vec2 a_velocity; // per instance: m/s

uniform vec2 u_scale;      // world m → clip space
uniform vec2 u_offset;
uniform float u_radius;    // kernel radius, m
uniform float u_speedRef;  // speed that counts as "fast", m/s

out vec2 v_uv;
out float v_speed;

void main() {
  v_uv = a_corner;
  v_speed = clamp(length(a_velocity) / u_speedRef, 0.0, 1.0);
  vec2 world = a_position + a_corner * u_radius;
  gl_Position = vec4(world * u_scale + u_offset, 0.0, 1.0);
}
