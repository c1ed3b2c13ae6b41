#version 300 es
// The band along the outside of the walls, as triangles, for the stencil
// that keeps the liquid surface from soaking into the walls.
layout(location = 0) in vec2 a_position; // m

uniform vec2 u_scale;
uniform vec2 u_offset;

void main() {
  gl_Position = vec4(a_position * u_scale + u_offset, 0.0, 1.0);
}
