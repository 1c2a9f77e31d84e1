// caligo raster path on the GPU: one triangle over the whole target (no vertex buffer: the
// corners come from gl_VertexID), for the per-pixel passes.
#version 330 core
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
