#version 300 es
// Writes only the stencil (colour writes are masked off).
precision mediump float;

out vec4 o_colour;

void main() {
  o_colour = vec4(0.0);
}
