#version 300 es
// Soft radial kernel w = (1 - r²)³, summed by additive blending into the
// field texture: R = Σw (the metaball field), G = Σw·speed (for colour).
precision highp float;

in vec2 v_uv;
in float v_speed;

uniform float u_gain; // 1 for float targets; < 1 keeps RGBA8 sums below 1

out vec4 o_field;

void main() {
  float r2 = dot(v_uv, v_uv);
  if (r2 >= 1.0) discard;
  float w = 1.0 - r2;
  w = w * w * w;
  o_field = vec4(w, w * v_speed, 0.0, 0.0) * u_gain;
}
