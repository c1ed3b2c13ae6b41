#version 300 es
// Raw particles: a small disc per particle (instanced quads, since point
// sizes are capped on some GPUs).
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec2 a_position;
layout(location = 2) in vec2 a_velocity;

uniform vec2 u_scale;
uniform vec2 u_offset;
uniform float u_radius;   // m
uniform float u_speedRef; // m/s

out vec2 v_uv;
out float v_speed;

void main() {
  v_uv = a_corner;
  v_speed = clamp(length(a_velocity) / u_speedRef, 0.0, 1.0);
  gl_Position = vec4((a_position + a_corner * u_radius) * u_scale + u_offset, 0.0, 1.0);
}
