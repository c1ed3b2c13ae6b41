#version 300 es
precision highp float;

in vec2 v_uv;
in float v_speed;

out vec4 o_colour;

void main() {
  float r2 = dot(v_uv, v_uv);
  if (r2 >= 1.0) discard;
  // Slow blue to fast white, as the surface's speed colouring.
  vec3 c = mix(vec3(0.15, 0.45, 0.90), vec3(0.90, 0.97, 1.00), v_speed);
  float a = 1.0 - smoothstep(0.7, 1.0, r2);
  o_colour = vec4(c * a, a);
}
