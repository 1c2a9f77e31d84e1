// caligo raster path on the GPU, pass 2: a pixel of a splat gains row[j] · column[i], the one
// single-precision multiply the CPU's splat makes; additive blending adds it to the display
// frame in the lights' order (OpenGL blends instances in order), as the CPU adds them.
#version 330 core
uniform ivec2 u_size;
uniform samplerBuffer u_weights;
flat in ivec4 v_footprint;
flat in int v_offset;
out float increment_cd_m2;
void main() {
  int i = int(gl_FragCoord.x) - v_footprint.x;
  int j = (u_size.y - 1 - int(gl_FragCoord.y)) - v_footprint.y;
  float column = texelFetch(u_weights, v_offset + i).x;
  float row = texelFetch(u_weights, v_offset + v_footprint.z + j).x;
  increment_cd_m2 = row * column;
}
