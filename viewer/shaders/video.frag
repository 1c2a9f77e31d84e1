// caligo raster path on the GPU, pass 3: the display luminance to 8-bit drive codes, the
// floating-point dither of raster/dither.hpp: the code lo just below l (L(lo) <= l < L(lo + 1)
// through the display's EOTF), then lo + 1 with probability (l - L(lo)) / (L(lo + 1) - L(lo))
// against this field's blue-noise threshold: unbiased in linear light at every code. NaN and
// negative light show as black, above-peak as the top code.
// u_code_light: L(c / 255) for c = 0..255 (single precision, as the CPU's tables);
// u_threshold: this field's 64 × 64 thresholds (dither_threshold), row y from the top at texel y.
#version 330 core
uniform ivec2 u_size;
uniform sampler2D u_display;
uniform sampler1D u_code_light;
uniform sampler2D u_threshold;
out uint code;

float light(int c) { return texelFetch(u_code_light, c, 0).x; }

void main() {
  ivec2 at = ivec2(gl_FragCoord.xy);
  int y = u_size.y - 1 - at.y;
  float raw = texelFetch(u_display, at, 0).x;
  float bottom = light(0), top = light(255);
  float l = raw > bottom ? (raw < top ? raw : top) : bottom;
  int lo = 0;
  for (int step = 128; step > 0; step >>= 1) {
    if (lo + step <= 255 && light(lo + step) <= l) lo += step;
  }
  float below = light(lo);
  float above = lo < 255 ? light(lo + 1) : below;
  float t = texelFetch(u_threshold, ivec2(at.x & 63, y & 63), 0).x;
  bool up = t * (above - below) < l - below;
  code = uint(lo + (up ? 1 : 0));
}
