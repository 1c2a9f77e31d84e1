// caligo viewer: the emulated display (cd/m² at the pilot's eye) on the desktop monitor.
// Preview mapping (docs/viewer.md): L / L_white, L_white the simulator display's peak (so its
// whole raster range fills the monitor's), through the sRGB encoding; the calligraphic spots far
// above the raster peak clip to white. The monitor is not the simulator's display: the preview
// shows where things are, never what the pilot's eye receives.
// False colour (u_false_colour = 1): log10 of the delivered visibility V_d at each light's
// footprint (u_visibility, 0 elsewhere) from 10^-1 (blue) through 1 (the threshold: white
// contour) to 10^2 (red), over the preview in grey.
#version 330 core
uniform sampler2D u_luminance;   // cd/m², rows from the top
uniform sampler2D u_visibility;  // V_d per pixel (0: no light there)
uniform float u_white_cd_m2;
uniform int u_false_colour;
in vec2 v_uv;
out vec4 colour;

float srgb(float v) {
  v = clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

vec3 ramp(float x) {  // x in [0, 1]: blue, cyan, green, yellow, red
  return clamp(vec3(1.5 - abs(4.0 * x - 3.0), 1.5 - abs(4.0 * x - 2.0), 1.5 - abs(4.0 * x - 1.0)),
               0.0, 1.0);
}

void main() {
  vec2 uv = vec2(v_uv.x, 1.0 - v_uv.y);
  float g = srgb(texture(u_luminance, uv).x / u_white_cd_m2);
  if (u_false_colour == 0) {
    colour = vec4(g, g, g, 1.0);
    return;
  }
  float vd = texture(u_visibility, uv).x;
  if (!(vd > 0.0)) {
    colour = vec4(vec3(0.35 * g), 1.0);
    return;
  }
  float x = clamp((log(vd) / log(10.0) + 1.0) / 3.0, 0.0, 1.0);
  bool contour = abs(log(vd) / log(10.0)) < 0.05;
  colour = vec4(contour ? vec3(1.0) : ramp(x), 1.0);
}
