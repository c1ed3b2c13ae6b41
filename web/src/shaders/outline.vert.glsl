#version 300 es
// Container outline as a triangle fan, for the stencil that clips the
// liquid surface to the inside of the walls.
layout(location = 0) in vec2 a_position; // m

uniform vec2 u_scale;
uniform vec2 u_offset;

void main() {
  gl_Position = vec4(a_position * u_scale + u_offset, 0.0, 1.0);
}
