#version 300 es
// One quad per particle (instanced), covering the kernel's support.
layout(location = 0) in vec2 a_corner;   // unit quad corner, [-1, 1]²
layout(location = 1) in vec2 a_position; // per instance: particle position, m
layout(location = 2) in vec2 a_velocity; // per instance: m/s

uniform vec2 u_scale;      // world m → clip space
uniform vec2 u_offset;
uniform float u_radius;    // kernel radius, m
uniform float u_speedRef;  // speed that counts as "fast", m/s
// A particle moving at speed v is drawn as an ellipse reaching
// max(u_radius, v·u_stretchTime) along its velocity (at most u_maxStretch
// radii) and u_radius across: consecutive particles of a jet, v·T apart
// when they left the nozzle T apart, then overlap, so a falling jet is one
// surface rather than beads or dashes, however thin it is.
uniform float u_stretchTime; // s
uniform float u_maxStretch;

out vec2 v_uv;
out float v_speed;

void main() {
  v_uv = a_corner;
  float speed = length(a_velocity);
  v_speed = clamp(speed / u_speedRef, 0.0, 1.0);
  vec2 along = speed > 1e-6 ? a_velocity / speed : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  float reach = clamp(speed * u_stretchTime, u_radius, u_maxStretch * u_radius);
  vec2 world = a_position + along * (a_corner.x * reach) + across * (a_corner.y * u_radius);
  gl_Position = vec4(world * u_scale + u_offset, 0.0, 1.0);
}
