#version 300 es
// Threshold pass: where the summed field crosses u_threshold is the liquid
// surface. The edge is anti-aliased over one pixel of field change
// (fwidth), so the surface is crisp and morphs smoothly as blobs merge.
precision highp float;

in vec2 v_clip;

uniform sampler2D u_field;
uniform float u_gain;
uniform float u_threshold;
uniform vec2 u_scale;      // world m → clip, to shade by depth
uniform vec2 u_offset;
uniform float u_level;     // world height of the fill level, m
uniform float u_depthRef;  // depth of the darkest shade, m
uniform int u_mode;        // 0: by depth, 1: by speed

out vec4 o_colour;

const vec3 SHALLOW = vec3(0.30, 0.66, 0.93);
const vec3 DEEP = vec3(0.04, 0.20, 0.52);
const vec3 SLOW = vec3(0.08, 0.30, 0.70);
const vec3 FAST = vec3(0.80, 0.93, 1.00);
const vec3 RIM = vec3(0.82, 0.94, 1.00);

void main() {
  vec4 f = texture(u_field, v_clip * 0.5 + 0.5);
  float field = f.r / u_gain;
  float speed = clamp(f.g / max(f.r, 1e-6), 0.0, 1.0);
  float edge = max(fwidth(field), 1e-4);
  float alpha = smoothstep(u_threshold - edge, u_threshold + edge, field);
  if (alpha <= 0.0) discard;

  vec2 world = (v_clip - u_offset) / u_scale;
  float depth = clamp((u_level - world.y) / u_depthRef, 0.0, 1.0);
  vec3 c;
  if (u_mode == 0) {
    c = mix(SHALLOW, DEEP, depth);
    c = mix(c, FAST, 0.35 * speed); // a hint of foam where it is fast
  } else {
    c = mix(SLOW, FAST, speed);
  }
  // Lighter rim: the field is lowest just inside the surface.
  float rim = 1.0 - smoothstep(u_threshold, 2.2 * u_threshold, field);
  c = mix(c, RIM, 0.6 * rim);
  o_colour = vec4(c * alpha, alpha); // premultiplied
}
