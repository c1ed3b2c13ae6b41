#version 300 es
// One triangle that covers the screen; v_clip is the clip-space position.
out vec2 v_clip;

void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_clip = p;
  gl_Position = vec4(p, 0.0, 1.0);
}
