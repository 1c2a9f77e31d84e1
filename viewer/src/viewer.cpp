#include "caligo/viewer/viewer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <thread>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "caligo/core/instrument.hpp"
#include "caligo/host/frame_loop.hpp"
#include "caligo/raster/image_io.hpp"
#include "caligo/viewer/gpu_raster.hpp"
#include "gl.hpp"
#include "gl_objects.hpp"

namespace caligo::viewer {
namespace {

using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Writes `text` to `path`; the error, or "" when written.
std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (f) f << text;
  if (!f) return path + ": cannot write the file";
  return "";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

struct Viewer::State {
  ViewerSetup setup;
  GlWindow window;
  // The refinement state: the light properties over the scene, the threshold curve once the
  // tool edited it (else the setup's model), the edits to undo and redo.
  LightOverrides overrides;
  std::unique_ptr<CustomThreshold> curve;
  const ThresholdModel* threshold = nullptr;
  struct Edit {
    std::optional<std::vector<ThresholdPoint>> points;  // the curve before (none: the model)
    LightOverrides overrides;
    std::string what;
  };
  std::vector<Edit> undo_stack, redo_stack;
  std::vector<std::string> curve_changes, light_changes;
  std::string threshold_baseline;
  Overlay before;                   // the overlay before the last edit
  std::optional<Pick> pick_before;  // and the picked light then
  Scene scene_now;                  // the scene with the overrides applied
  std::unique_ptr<emulator::HybridEmulator> emulator;
  std::unique_ptr<GpuRasterPath> gpu;
  GLuint vao = 0, preview_prog = 0;
  std::vector<GLuint> luminance_tex, visibility_tex;

  // What the frame depends on.
  ConditionInputs base;
  EyePoint eye;
  emulator::DrawMode mode;
  double t_s = 0.0;  // session (timeline) time
  bool playing = false;
  int channel = -1;  // -1: all side by side
  bool visibility_view = false;
  bool dirty = true;
  std::uint64_t frame_number = 0;
  std::string error;  // the last setting that could not be applied (shown in the panel)

  // The current frame.
  Conditions conditions;
  emulator::EmulatedFrame frame;
  emulator::ModeVerification verification;
  Overlay overlay;
  std::optional<Pick> last_pick;
  bool imgui = false;

  State(ViewerSetup s, const WindowOptions& w)
      : setup(std::move(s)),
        window(w),
        overrides(setup.overrides),
        base(setup.inputs),
        eye(setup.eye),
        mode(setup.mode) {
    threshold = setup.threshold;
    threshold_baseline = std::string(setup.threshold->name());
    if (const auto* c = dynamic_cast<const CustomThreshold*>(setup.threshold)) {
      curve = std::make_unique<CustomThreshold>(*c);
      threshold = curve.get();
      threshold_baseline = c->history().baseline.empty() ? c->label() : c->history().baseline;
      curve_changes = c->history().changes;
    }
    light_changes = overrides.history.changes;
    rebuild();
    glGenVertexArrays(1, &vao);
    preview_prog = build_program("preview.vert", "preview.frag");
    for (const Channel& c : emulator->channels()) {
      luminance_tex.push_back(
          make_texture_2d(GL_R32F, c.width_px, c.height_px, GL_RED, GL_FLOAT, GL_LINEAR));
      visibility_tex.push_back(
          make_texture_2d(GL_R32F, c.width_px, c.height_px, GL_RED, GL_FLOAT, GL_LINEAR));
    }
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left behind
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    imgui = true;
    check_gl("opening the viewer");
  }

  ~State() {
    if (imgui) {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
    glDeleteTextures(static_cast<GLsizei>(luminance_tex.size()), luminance_tex.data());
    glDeleteTextures(static_cast<GLsizei>(visibility_tex.size()), visibility_tex.data());
    glDeleteProgram(preview_prog);
    glDeleteVertexArrays(1, &vao);
    gpu.reset();  // its GL objects go before the context
  }

  static emulator::EmulatorOptions emulator_options(const ViewerSetup& s) {
    emulator::EmulatorOptions o;
    o.integration_fields = s.integration_fields;
    return o;
  }

  // The emulator of the current scene (the overrides applied) and threshold model, and its GPU
  // path: every mode's host renders its surfaces alike (the modes differ in their lights, which
  // the GPU path is given), so one serves them all.
  void rebuild() {
    gpu.reset();  // it refers to the emulator's renderer
    scene_now = apply_light_overrides(setup.scene, overrides);
    emulator = std::make_unique<emulator::HybridEmulator>(
        scene_now, raster::display_channels(setup.display, setup.channels), setup.display,
        setup.projector, *threshold, emulator_options(setup));
    gpu = std::make_unique<GpuRasterPath>(emulator->host(mode).renderer(), emulator->channels());
    dirty = true;
  }

  // Recomputes the frame when something it depends on changed. Throws what resolve_conditions
  // throws for a setting no atmosphere gives.
  void update() {
    if (!dirty) return;
    const auto t0 = Clock::now();
    const ConditionInputs in = host::inputs_at(base, setup.timeline, t_s);
    conditions = resolve_conditions(scene_now, *threshold, in);
    frame = emulator->emulate(conditions, eye, mode, frame_number, gpu.get());
    verification = emulator::verify_mode(frame, *threshold);
    overlay = Overlay{};
    overlay.t_s = t_s;
    overlay.rvr_set_m = conditions.rvr.value();
    overlay.rvr_seen_m = verification.rvr_seen_m;
    overlay.farthest_seen_m = verification.farthest_seen_m;
    overlay.lights_drawn = verification.lights_drawn;
    overlay.lights_seen = verification.lights_seen;
    overlay.raster_lights = verification.raster_lights;
    overlay.calligraphic_lights = verification.calligraphic_lights;
    overlay.mode = mode;
    // The textures the window shows: the composite, and V_d over each light's footprint.
    for (std::size_t k = 0; k < frame.channels.size(); ++k) {
      const emulator::ChannelEmulation& ce = frame.channels[k];
      const int w = ce.composite.width(), h = ce.composite.height();
      glBindTexture(GL_TEXTURE_2D, luminance_tex[k]);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT,
                      ce.composite.luminance().data());
      std::vector<float> vis(static_cast<std::size_t>(w) * h, 0.0f);
      for (const emulator::LightMeasurement& m : verification.lights) {
        if (m.channel != k) continue;
        const emulator::DrawnLight* d = drawn(static_cast<int>(k), m.id);
        if (d == nullptr) continue;
        const int r = std::max(2, d->radius_px);
        const int cx = static_cast<int>(std::floor(d->x_px)),
                  cy = static_cast<int>(std::floor(d->y_px));
        for (int y = std::max(0, cy - r); y <= std::min(h - 1, cy + r); ++y) {
          for (int x = std::max(0, cx - r); x <= std::min(w - 1, cx + r); ++x) {
            float& v = vis[static_cast<std::size_t>(y) * w + x];
            v = std::max(v, static_cast<float>(std::max(m.display_visibility, 1e-3)));
          }
        }
      }
      glBindTexture(GL_TEXTURE_2D, visibility_tex[k]);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_FLOAT, vis.data());
    }
    check_gl("uploading the emulated frame");
    overlay.emulate_s = std::chrono::duration<double>(Clock::now() - t0).count();
    dirty = false;
    // The picked light as this frame shows it (an edit's effect on it).
    if (last_pick) last_pick = pick_now(last_pick->channel, last_pick->x_px, last_pick->y_px);
  }

  // --- Refinement (the paper's Figs. 8 and 9) ---------------------------------------------

  // The curve the threshold tool edits: the setup's custom one, or one started through the
  // setup's model, sampled a decade apart (the display is then calibrated to it).
  void ensure_curve() {
    if (curve) return;
    std::vector<ThresholdPoint> points;
    for (int x = -4; x <= 4; ++x) {
      points.push_back(
          {static_cast<double>(x),
           std::log10(setup.threshold->threshold(CandelaPerM2(std::pow(10.0, x))).value())});
    }
    const std::string name(setup.threshold->name());
    curve = std::make_unique<CustomThreshold>(std::move(points), "refined from " + name);
    threshold_baseline = name + " sampled at log10 B = -4..4 cd/m2";
    threshold = curve.get();
    rebuild();
  }

  Edit current(std::string what) const {
    Edit e;
    if (curve) e.points = curve->points();
    e.overrides = overrides;
    e.what = std::move(what);
    return e;
  }

  // A new curve: refused (the message returned, the curve kept) when not monotone in B.
  std::string edit_curve(std::vector<ThresholdPoint> points, const std::string& what) {
    ensure_curve();
    Edit was = current(what);
    try {
      curve->set_points(std::move(points));
    } catch (const std::invalid_argument& e) {
      return std::string("refused: ") + e.what();
    }
    undo_stack.push_back(std::move(was));
    redo_stack.clear();
    before = overlay, pick_before = last_pick;
    curve_changes.push_back(what);
    dirty = true;
    return "";
  }

  // New light properties: refused when a light cannot take them.
  std::string edit_lights(LightOverrides next, const std::string& what) {
    try {
      (void)apply_light_overrides(setup.scene, next);
    } catch (const std::invalid_argument& e) {
      return std::string("refused: ") + e.what();
    }
    undo_stack.push_back(current(what));
    redo_stack.clear();
    before = overlay, pick_before = last_pick;
    next.history = overrides.history;
    overrides = std::move(next);
    light_changes.push_back(what);
    rebuild();
    return "";
  }

  void restore(const Edit& e) {
    if (e.points) {
      ensure_curve();
      curve->set_points(*e.points);
    }
    overrides = e.overrides;
    rebuild();
  }

  std::string undo() {
    if (undo_stack.empty()) return "nothing to undo";
    Edit e = std::move(undo_stack.back());
    undo_stack.pop_back();
    redo_stack.push_back(current(e.what));
    before = overlay, pick_before = last_pick;
    restore(e);
    (e.points ? curve_changes : light_changes).push_back("undo: " + e.what);
    return "";
  }

  std::string redo() {
    if (redo_stack.empty()) return "nothing to redo";
    Edit e = std::move(redo_stack.back());
    redo_stack.pop_back();
    undo_stack.push_back(current(e.what));
    before = overlay, pick_before = last_pick;
    restore(e);
    (e.points ? curve_changes : light_changes).push_back("redo: " + e.what);
    return "";
  }

  // The light properties `light KIND|#ID PROPERTY VALUE` sets.
  std::string edit_light_property(bool by_id, std::uint32_t id, LightKind kind,
                                  const std::string& property, double value) {
    LightOverrides next = overrides;
    LightProperties& p = by_id ? next.by_id[id] : next.by_kind[kind];
    const char* key = property == "candela"  ? "intensity_cd"
                      : property == "lens"   ? "lens_diameter_m"
                      : property == "beam-h" ? "beam_horizontal_deg"
                                             : "beam_vertical_deg";
    std::optional<double>& field = property == "candela"  ? p.intensity_cd
                                   : property == "lens"   ? p.lens_diameter_m
                                   : property == "beam-h" ? p.beam_horizontal_deg
                                                          : p.beam_vertical_deg;
    // The value it had: the scene's (with the overrides) at the first light it reaches.
    double was = 0.0;
    for (const LightPoint& l : scene_now.lights) {
      if (by_id ? l.id != id : l.kind != kind) continue;
      const LightDefinition& d = scene_now.definitions.at(l.definition);
      was = property == "candela"  ? d.intensity.value()
            : property == "lens"   ? d.lens_diameter.value()
            : property == "beam-h" ? d.beam.main_horizontal_deg
                                   : d.beam.main_vertical_deg;
      break;
    }
    field = value;
    const std::string who = by_id ? "light " + std::to_string(id) : std::string(to_string(kind));
    return edit_lights(std::move(next),
                       who + ": " + key + " " + number_text(was) + " -> " + number_text(value));
  }

  std::string save_threshold(const std::string& path) {
    ensure_curve();
    CustomThreshold c = *curve;
    c.set_history({threshold_baseline, setup.author, utc_now(), curve_changes});
    return write_file(path, threshold_calibration_toml(c));
  }

  std::string save_lights(const std::string& path) const {
    LightOverrides o = overrides;
    o.history = {o.history.baseline.empty() ? "scene " + setup.scene_name : o.history.baseline,
                 setup.author, utc_now(), light_changes};
    return write_file(path, light_overrides_toml(o));
  }

  std::string load_threshold(const std::string& path) {
    try {
      CustomThreshold c = load_threshold_calibration(path);
      undo_stack.push_back(current("load " + path));
      redo_stack.clear();
      before = overlay, pick_before = last_pick;
      threshold_baseline = c.history().baseline.empty() ? path : c.history().baseline;
      curve_changes = c.history().changes;
      curve = std::make_unique<CustomThreshold>(std::move(c));
      threshold = curve.get();
      rebuild();
      return "";
    } catch (const CalibrationError& e) {
      return e.what();  // the curve stays as it was
    }
  }

  std::string load_lights(const std::string& path) {
    try {
      LightOverrides o = load_light_overrides(path);
      const std::vector<std::string> changes = o.history.changes;
      const std::string refused = edit_lights(o, "load " + path);
      if (!refused.empty()) return path + ": " + refused;
      overrides.history = o.history;
      light_changes = changes;
      return "";
    } catch (const LightOverridesError& e) {
      return e.what();
    }
  }

  const emulator::DrawnLight* drawn(int channel_index, std::uint32_t id) const {
    if (channel_index < 0 || static_cast<std::size_t>(channel_index) >= frame.channels.size()) {
      return nullptr;
    }
    for (const emulator::DrawnLight& d :
         frame.channels[static_cast<std::size_t>(channel_index)].lights) {
      if (d.id == id) return &d;
    }
    return nullptr;
  }

  Pick pick(int channel_index, double x, double y) {
    update();
    return pick_now(channel_index, x, y);
  }

  // The pick in the current frame, as it is.
  Pick pick_now(int channel_index, double x, double y) const {
    Pick p;
    p.channel = channel_index, p.x_px = x, p.y_px = y;
    if (channel_index < 0 || static_cast<std::size_t>(channel_index) >= frame.channels.size()) {
      return p;
    }
    double best = 0.0;
    const emulator::LightMeasurement* found = nullptr;
    const emulator::DrawnLight* found_d = nullptr;
    for (const emulator::LightMeasurement& m : verification.lights) {
      if (m.channel != channel_index) continue;
      const emulator::DrawnLight* d = drawn(channel_index, m.id);
      if (d == nullptr) continue;
      const double dist = std::hypot(d->x_px - x, d->y_px - y);
      // Within its footprint (at least two pixels: a click is not that precise).
      if (dist > std::max(2.0, static_cast<double>(d->radius_px))) continue;
      if (found == nullptr || dist < best) best = dist, found = &m, found_d = d;
    }
    if (found == nullptr) return p;
    p.found = true;
    p.light = *found;
    p.distance_px = best;
    p.sigma_px = found_d->sigma_px, p.radius_px = found_d->radius_px;
    p.illuminance_lx = found_d->illuminance_lx;
    const Channel& ch = emulator->channels()[static_cast<std::size_t>(channel_index)];
    const double arcmin_per_px = ch.horizontal_fov_deg * 60.0 / ch.width_px;
    p.fwhm_arcmin = 2.3548200450309493 * found_d->sigma_px * arcmin_per_px;
    if (found_d->path == DisplayPath::calligraphic) {
      for (const calligraphic::FieldPoint& fp :
           frame.channels[static_cast<std::size_t>(channel_index)].field.points) {
        if (fp.light_id == found->id) {
          p.dwell_s = fp.beam.dwell_quanta * emulator->projector(mode).dwell_quantum_s;
        }
      }
    }
    return p;
  }

  // The channels' rectangles in the window's framebuffer (x, y from the bottom-left, w, h).
  std::vector<std::array<int, 4>> layout(int fb_w, int fb_h) const {
    std::vector<std::array<int, 4>> out;
    const auto n = static_cast<int>(emulator->channels().size());
    const int shown = channel < 0 ? n : 1;
    const Channel& c = emulator->channels().front();
    const double aspect = static_cast<double>(c.width_px) / c.height_px;
    int w = fb_w / shown, h = static_cast<int>(w / aspect);
    if (h > fb_h) h = fb_h, w = static_cast<int>(h * aspect);
    const int y0 = (fb_h - h) / 2, x0 = (fb_w - w * shown) / 2;
    for (int k = 0; k < n; ++k) {
      const int slot = channel < 0 ? k : (k == channel ? 0 : -1);
      out.push_back({slot < 0 ? -1 : x0 + slot * w, y0, slot < 0 ? 0 : w, h});
    }
    return out;
  }

  void draw_previews(int fb_w, int fb_h) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glUseProgram(preview_prog);
    glBindVertexArray(vao);
    glUniform1f(glGetUniformLocation(preview_prog, "u_white_cd_m2"),
                static_cast<float>(setup.display.eotf.peak().value()));
    glUniform1i(glGetUniformLocation(preview_prog, "u_false_colour"), visibility_view ? 1 : 0);
    glUniform1i(glGetUniformLocation(preview_prog, "u_luminance"), 0);
    glUniform1i(glGetUniformLocation(preview_prog, "u_visibility"), 1);
    const auto rects = layout(fb_w, fb_h);
    for (std::size_t k = 0; k < rects.size(); ++k) {
      if (rects[k][2] <= 0) continue;
      glViewport(rects[k][0], rects[k][1], rects[k][2], rects[k][3]);
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, luminance_tex[k]);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, visibility_tex[k]);
      glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    glActiveTexture(GL_TEXTURE0);
    glViewport(0, 0, fb_w, fb_h);
  }

  // A click at window pixel (x, y from the top-left, in framebuffer pixels): a pick.
  void click(double x, double y, int fb_w, int fb_h) {
    const auto rects = layout(fb_w, fb_h);
    for (std::size_t k = 0; k < rects.size(); ++k) {
      const auto& r = rects[k];
      if (r[2] <= 0) continue;
      const double top = fb_h - (r[1] + r[3]);
      if (x < r[0] || x >= r[0] + r[2] || y < top || y >= top + r[3]) continue;
      const Channel& c = emulator->channels()[k];
      last_pick =
          pick(static_cast<int>(k), (x - r[0]) * c.width_px / r[2], (y - top) * c.height_px / r[3]);
      return;
    }
  }

  void panel() {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::Begin("caligo", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    float rvr_ft = static_cast<float>(base.rvr.value() / 0.3048);
    if (ImGui::SliderFloat("RVR (ft)", &rvr_ft, 300.0f, 6000.0f, "%.0f ft")) {
      base.rvr = feet(std::round(rvr_ft)), base.mor.reset(), dirty = true;
    }
    if (base.time) {
      const double day = std::floor(base.time->unix_seconds / 86400.0) * 86400.0;
      float hour = static_cast<float>((base.time->unix_seconds - day) / 3600.0);
      if (ImGui::SliderFloat("time (h UTC)", &hour, 0.0f, 23.99f, "%.2f h")) {
        base.time = UtcTime{day + std::round(hour * 3600.0)}, dirty = true;
      }
    }
    int step = base.light_steps.all;
    if (ImGui::SliderInt("light step", &step, 1, 5)) base.light_steps.all = step, dirty = true;
    const char* modes[] = {"raster", "calligraphic", "mixed", "split"};
    int m = static_cast<int>(mode);
    if (ImGui::Combo("drawing", &m, modes, 4))
      mode = static_cast<emulator::DrawMode>(m), dirty = true;
    int ch = channel + 1;
    std::string names = "all side by side";
    names.push_back('\0');
    for (const Channel& c : emulator->channels()) names += c.name + '\0';
    names.push_back('\0');
    if (ImGui::Combo("channels", &ch, names.c_str())) channel = ch - 1;
    ImGui::Checkbox("false colour V_d", &visibility_view);
    ImGui::Separator();
    const double duration = timeline_duration();
    if (ImGui::Button(playing ? "pause" : "play")) playing = !playing;
    ImGui::SameLine();
    float t = static_cast<float>(t_s);
    if (ImGui::SliderFloat("t (s)", &t, 0.0f, static_cast<float>(std::max(duration, 1.0)))) {
      t_s = t, dirty = true;
    }
    ImGui::Text("eye  E %.1f  N %.1f  U %.1f m  hdg %.1f  pitch %.1f deg", eye.east_m, eye.north_m,
                eye.up_m, eye.heading_deg, eye.pitch_deg);
    ImGui::Separator();
    ImGui::Text("RVR set %.0f m (%.0f ft)   seen (edge) %.0f m", overlay.rvr_set_m,
                overlay.rvr_set_m / 0.3048, overlay.rvr_seen_m);
    for (int k = 0; k < kLightKindCount; ++k) {
      const double far = overlay.farthest_seen_m[static_cast<std::size_t>(k)];
      if (far > 0.0) {
        ImGui::Text("  farthest %-14s %7.0f m",
                    std::string(to_string(static_cast<LightKind>(k))).c_str(), far);
      }
    }
    ImGui::Text("lights seen %d of %d drawn (raster %d, calligraphic %d); frame %.2f s",
                overlay.lights_seen, overlay.lights_drawn, overlay.raster_lights,
                overlay.calligraphic_lights, overlay.emulate_s);
    if (last_pick) {
      ImGui::Separator();
      const Pick& p = *last_pick;
      if (!p.found) {
        ImGui::Text("pick (%.0f, %.0f) ch %d: no light there", p.x_px, p.y_px, p.channel);
      } else {
        ImGui::Text("light %u  %s  %s", p.light.id, std::string(to_string(p.light.kind)).c_str(),
                    std::string(to_string(p.light.path)).c_str());
        ImGui::Text("distance %.0f m  E %.3g lx  V %.3g  V_d %.3g (%s)", p.light.range_m,
                    p.illuminance_lx, p.light.visibility, p.light.display_visibility,
                    p.light.seen ? "seen" : "not seen");
        if (p.light.path == DisplayPath::calligraphic) {
          ImGui::Text("beam spot %.2f arcmin FWHM, dwell %.2f us", p.fwhm_arcmin, p.dwell_s * 1e6);
        } else {
          ImGui::Text("profile %.2f arcmin FWHM (sigma %.2f px, radius %d px)", p.fwhm_arcmin,
                      p.sigma_px, p.radius_px);
        }
      }
    }
    if (!error.empty()) {
      ImGui::Separator();
      ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", error.c_str());
    }
    ImGui::End();
  }

  // The threshold tool (the paper's Fig. 9): log E_t against log B, the FAA, ICAO and Blackwell
  // curves for reference, the current background marked, the control points dragged (a drag
  // that would not keep the curve monotone in B is refused with a message), added, removed.
  char threshold_path[256] = "threshold.toml";
  char lights_path[256] = "lights.toml";
  int dragged = -1, selected = -1;
  ThresholdPoint drag_to{};
  std::string tool_message;

  void threshold_panel() {
    // The tools start folded, so that the display stays in view (a click on the title opens them).
    ImGui::SetNextWindowPos(ImVec2(8, 330), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
    ImGui::Begin("threshold curve (Fig. 9)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    constexpr double x0 = -5.0, x1 = 5.0, y0 = -8.0, y1 = -2.0;
    const ImVec2 size(380.0f, 220.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("plot", size);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const auto at = [&](double x, double y) {
      return ImVec2(p0.x + static_cast<float>((x - x0) / (x1 - x0)) * size.x,
                    p0.y + static_cast<float>(1.0 - (y - y0) / (y1 - y0)) * size.y);
    };
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(18, 18, 22, 255));
    for (int x = -5; x <= 5; ++x) dl->AddLine(at(x, y0), at(x, y1), IM_COL32(45, 45, 50, 255));
    for (int y = -8; y <= -2; ++y) dl->AddLine(at(x0, y), at(x1, y), IM_COL32(45, 45, 50, 255));
    const auto plot = [&](const ThresholdModel& m, ImU32 colour, float width) {
      ImVec2 last{};
      for (int i = 0; i <= 100; ++i) {
        const double x = x0 + (x1 - x0) * i / 100.0;
        const double y = std::log10(m.threshold(CandelaPerM2(std::pow(10.0, x))).value());
        const ImVec2 p = at(x, std::clamp(y, y0, y1));
        if (i > 0) dl->AddLine(last, p, colour, width);
        last = p;
      }
    };
    static const FaaThreshold faa;
    static const IcaoThreshold icao;
    static const BlackwellThreshold blackwell;
    plot(faa, IM_COL32(90, 160, 255, 255), 1.0f);
    plot(icao, IM_COL32(90, 220, 120, 255), 1.0f);
    plot(blackwell, IM_COL32(230, 160, 60, 255), 1.0f);
    plot(*threshold, IM_COL32(255, 255, 255, 255), 2.0f);
    const double xb = std::log10(std::max(conditions.background.value(), 1e-12));
    dl->AddLine(at(xb, y0), at(xb, y1), IM_COL32(255, 80, 80, 200), 1.0f);
    if (curve) {
      const std::vector<ThresholdPoint>& pts = curve->points();
      for (int k = 0; k < static_cast<int>(pts.size()); ++k) {
        const ThresholdPoint& p = k == dragged ? drag_to : pts[static_cast<std::size_t>(k)];
        const ImVec2 c = at(p.log10_background_cd_m2, p.log10_threshold_lx);
        ImGui::SetCursorScreenPos(ImVec2(c.x - 6.0f, c.y - 6.0f));
        ImGui::PushID(k);
        ImGui::InvisibleButton("point", ImVec2(12.0f, 12.0f));
        if (ImGui::IsItemActivated())
          dragged = k, selected = k, drag_to = pts[static_cast<std::size_t>(k)];
        if (ImGui::IsItemActive() && dragged == k) {
          const ImVec2 m = ImGui::GetIO().MousePos;
          drag_to.log10_background_cd_m2 = x0 + (m.x - p0.x) / size.x * (x1 - x0);
          drag_to.log10_threshold_lx = y0 + (1.0 - (m.y - p0.y) / size.y) * (y1 - y0);
        }
        if (ImGui::IsItemDeactivated() && dragged == k) {
          std::vector<ThresholdPoint> moved = pts;
          const ThresholdPoint was = moved[static_cast<std::size_t>(k)];
          moved[static_cast<std::size_t>(k)] = drag_to;
          tool_message =
              edit_curve(std::move(moved), "point " + std::to_string(k + 1) + ": (" +
                                               number_text(was.log10_background_cd_m2) + ", " +
                                               number_text(was.log10_threshold_lx) + ") -> (" +
                                               number_text(drag_to.log10_background_cd_m2) + ", " +
                                               number_text(drag_to.log10_threshold_lx) + ")");
          dragged = -1;
        }
        ImGui::PopID();
        dl->AddCircleFilled(
            c, 4.0f, k == selected ? IM_COL32(255, 220, 0, 255) : IM_COL32(255, 255, 255, 255));
      }
      ImGui::SetCursorScreenPos(ImVec2(p0.x, p0.y + size.y + 4.0f));
    }
    ImGui::TextColored(ImVec4(0.35f, 0.63f, 1.0f, 1.0f), "FAA");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.35f, 0.86f, 0.47f, 1.0f), "ICAO");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.9f, 0.63f, 0.24f, 1.0f), "Blackwell");
    ImGui::SameLine();
    ImGui::Text("this display: %s   B = %.3g cd/m2 (red)", std::string(threshold->name()).c_str(),
                conditions.background.value());
    ImGui::Text("log10 B -5..5 (x), log10 E_t -8..-2 lx (y)");
    // The instrument follows the curve: the RVR set stays, sigma (what the pilot sees) changes.
    ImGui::Text("RVR set %.0f m stays; sigma %.5f /m (%s)   before the last edit: seen %.0f m",
                conditions.rvr.value(), conditions.extinction.sigma.value(),
                conditions.extinction.governing == GoverningLaw::allard ? "Allard" : "Koschmieder",
                before.rvr_seen_m);
    if (ImGui::Button("start a curve here") && !curve) ensure_curve();
    ImGui::SameLine();
    if (ImGui::Button("add at B") && curve) {
      std::vector<ThresholdPoint> pts = curve->points();
      const double y = std::log10(threshold->threshold(conditions.background).value());
      auto it = pts.begin();
      while (it != pts.end() && it->log10_background_cd_m2 < xb) ++it;
      pts.insert(it, {xb, y});
      tool_message = edit_curve(std::move(pts),
                                "point added at (" + number_text(xb) + ", " + number_text(y) + ")");
    }
    ImGui::SameLine();
    if (ImGui::Button("remove") && curve && selected >= 0 &&
        selected < static_cast<int>(curve->points().size())) {
      std::vector<ThresholdPoint> pts = curve->points();
      pts.erase(pts.begin() + selected);
      tool_message =
          edit_curve(std::move(pts), "point " + std::to_string(selected + 1) + " removed");
      selected = -1;
    }
    ImGui::SameLine();
    if (ImGui::Button("undo")) tool_message = undo();
    ImGui::SameLine();
    if (ImGui::Button("redo")) tool_message = redo();
    ImGui::InputText("##threshold file", threshold_path, sizeof threshold_path);
    ImGui::SameLine();
    if (ImGui::Button("save curve")) tool_message = save_threshold(threshold_path);
    ImGui::SameLine();
    if (ImGui::Button("load curve")) tool_message = load_threshold(threshold_path);
    ImGui::End();
  }

  // The light-property tool (the paper's Fig. 8): per kind, and for the picked light, the
  // candela rating, lens size and main-beam spreads; the farthest seen before and after.
  void lights_panel() {
    ImGui::SetNextWindowPos(ImVec2(8, 360), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
    ImGui::Begin("light properties (Fig. 8)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    const auto editor = [&](bool by_id, std::uint32_t id, LightKind kind, const LightPoint& l) {
      const LightDefinition& d = scene_now.definitions.at(l.definition);
      float values[4] = {static_cast<float>(d.intensity.value()),
                         static_cast<float>(d.lens_diameter.value()),
                         static_cast<float>(d.beam.main_horizontal_deg),
                         static_cast<float>(d.beam.main_vertical_deg)};
      const char* names[4] = {"cd", "lens m", "beam h deg", "beam v deg"};
      const char* properties[4] = {"candela", "lens", "beam-h", "beam-v"};
      for (int i = 0; i < 4; ++i) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80.0f);
        const std::string label =
            std::string(names[i]) + "##" +
            std::to_string(by_id ? id : 1000000u + static_cast<unsigned>(kind));
        if (ImGui::InputFloat(label.c_str(), &values[i], 0.0f, 0.0f, "%.4g",
                              ImGuiInputTextFlags_EnterReturnsTrue)) {
          tool_message = edit_light_property(by_id, id, kind, properties[i], values[i]);
        }
      }
    };
    for (int k = 0; k < kLightKindCount; ++k) {
      const auto kind = static_cast<LightKind>(k);
      const auto first = std::find_if(scene_now.lights.begin(), scene_now.lights.end(),
                                      [kind](const LightPoint& l) { return l.kind == kind; });
      if (first == scene_now.lights.end()) continue;
      ImGui::Text("%-12s seen %5.0f -> %5.0f m", std::string(to_string(kind)).c_str(),
                  before.farthest_seen_m[static_cast<std::size_t>(k)],
                  overlay.farthest_seen_m[static_cast<std::size_t>(k)]);
      editor(false, 0, kind, *first);
    }
    if (last_pick && last_pick->found) {
      const std::uint32_t id = last_pick->light.id;
      const auto l = std::find_if(scene_now.lights.begin(), scene_now.lights.end(),
                                  [id](const LightPoint& p) { return p.id == id; });
      if (l != scene_now.lights.end()) {
        ImGui::Separator();
        ImGui::Text("picked light %u (%s): E %.3g lx, V %.3g, V_d %.3g", id,
                    std::string(to_string(l->kind)).c_str(), last_pick->illuminance_lx,
                    last_pick->light.visibility, last_pick->light.display_visibility);
        if (pick_before && pick_before->found && pick_before->light.id == id) {
          ImGui::Text("  before the last edit: E %.3g lx, V %.3g, V_d %.3g",
                      pick_before->illuminance_lx, pick_before->light.visibility,
                      pick_before->light.display_visibility);
        }
        editor(true, id, l->kind, *l);
      }
    }
    ImGui::InputText("##lights file", lights_path, sizeof lights_path);
    ImGui::SameLine();
    if (ImGui::Button("save lights")) tool_message = save_lights(lights_path);
    ImGui::SameLine();
    if (ImGui::Button("load lights")) tool_message = load_lights(lights_path);
    if (!tool_message.empty())
      ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.3f, 1.0f), "%s", tool_message.c_str());
    ImGui::End();
  }

  double timeline_duration() const {
    if (setup.timeline.duration_s) return *setup.timeline.duration_s;
    return setup.timeline.keys.empty() ? 0.0 : setup.timeline.keys.back().t_s;
  }

  // Mouse: right-drag turns the eye (0.1 degree a pixel), the wheel moves it along its heading
  // (10 m a notch). Keys: W/S forward and back (10 m, shift 100 m), A/D heading, R/F up and
  // down (1 m), arrows up/down pitch, space play/pause, V false colour, 0 all channels, 1-9 one.
  void mouse() {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
      const ImVec2 d = ImGui::GetMouseDragDelta(ImGuiMouseButton_Right);
      ImGui::ResetMouseDragDelta(ImGuiMouseButton_Right);
      if (d.x != 0.0f || d.y != 0.0f) {
        eye.heading_deg = std::fmod(eye.heading_deg + 0.1 * d.x + 360.0, 360.0);
        eye.pitch_deg = std::clamp(eye.pitch_deg - 0.1 * d.y, -89.0, 89.0);
        dirty = true;
      }
    }
    if (io.MouseWheel != 0.0f) move_forward(10.0 * io.MouseWheel);
  }

  void keys() {
    GLFWwindow* w = window.handle();
    if (ImGui::GetIO().WantCaptureKeyboard) return;
    const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    const auto pressed = [&](int key) { return ImGui::IsKeyPressed(key); };
    const double stride = shift ? 100.0 : 10.0;
    if (pressed(GLFW_KEY_W)) move_forward(stride);
    if (pressed(GLFW_KEY_S)) move_forward(-stride);
    if (pressed(GLFW_KEY_A))
      eye.heading_deg = std::fmod(eye.heading_deg + 359.0, 360.0), dirty = true;
    if (pressed(GLFW_KEY_D))
      eye.heading_deg = std::fmod(eye.heading_deg + 1.0, 360.0), dirty = true;
    if (pressed(GLFW_KEY_R)) eye.up_m += 1.0, dirty = true;
    if (pressed(GLFW_KEY_F)) eye.up_m = std::max(0.5, eye.up_m - 1.0), dirty = true;
    if (pressed(GLFW_KEY_UP)) eye.pitch_deg = std::min(89.0, eye.pitch_deg + 0.5), dirty = true;
    if (pressed(GLFW_KEY_DOWN)) eye.pitch_deg = std::max(-89.0, eye.pitch_deg - 0.5), dirty = true;
    if (pressed(GLFW_KEY_SPACE)) playing = !playing;
    if (pressed(GLFW_KEY_V)) visibility_view = !visibility_view;
    if (pressed(GLFW_KEY_0)) channel = -1;
    for (int k = 1; k <= 9; ++k) {
      if (pressed(GLFW_KEY_0 + k) && k <= static_cast<int>(emulator->channels().size()))
        channel = k - 1;
    }
  }

  void move_forward(double m) {
    eye.east_m += m * std::sin(eye.heading_deg * kDeg);
    eye.north_m += m * std::cos(eye.heading_deg * kDeg);
    dirty = true;
  }

  // One window frame: the emulation when due, the previews, the panels.
  void draw() {
    try {
      update();
      error.clear();
    } catch (const std::exception& e) {
      error = e.what();
      dirty = false;  // keep the last frame until a setting changes again
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window.handle(), &fb_w, &fb_h);
    draw_previews(fb_w, fb_h);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    panel();
    threshold_panel();
    lights_panel();
    keys();
    mouse();
    if (ImGui::IsMouseClicked(0) && !ImGui::GetIO().WantCaptureMouse) {
      const ImVec2 pos = ImGui::GetMousePos();
      int win_w = 0, win_h = 0;
      glfwGetWindowSize(window.handle(), &win_w, &win_h);
      const double sx = win_w > 0 ? static_cast<double>(fb_w) / win_w : 1.0;
      const double sy = win_h > 0 ? static_cast<double>(fb_h) / win_h : 1.0;
      click(pos.x * sx, pos.y * sy, fb_w, fb_h);
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    check_gl("drawing the window");
  }

  ViewerEvent screenshot(const std::string& path) {
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window.handle(), &fb_w, &fb_h);
    std::vector<std::uint8_t> raw(static_cast<std::size_t>(fb_w) * fb_h * 3), rows(raw.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, raw.data());
    check_gl("reading the window back");
    const std::size_t stride = static_cast<std::size_t>(fb_w) * 3;
    for (int y = 0; y < fb_h; ++y) {
      std::memcpy(&rows[static_cast<std::size_t>(y) * stride],
                  &raw[static_cast<std::size_t>(fb_h - 1 - y) * stride], stride);
    }
    raster::write_png_rgb8(path, fb_w, fb_h, rows);
    ViewerEvent e;
    e.path = path, e.width_px = fb_w, e.height_px = fb_h;
    return e;
  }

  void apply(const ScriptAction& a, const std::function<void(const ViewerEvent&)>& on_event,
             const std::string& script_name) {
    const auto where = [&] { return script_name + ":" + std::to_string(a.line) + ": "; };
    ViewerEvent e;
    try {
      switch (a.kind) {
        case ActionKind::rvr:
          base.rvr = Metres(a.value), base.mor.reset(), dirty = true;
          break;
        case ActionKind::time:
          base.time = a.time, dirty = true;
          break;
        case ActionKind::background:
          base.background = CandelaPerM2(a.value), dirty = true;
          break;
        case ActionKind::step: {
          base.light_steps = parse_circuit_steps(a.text, setup.scene.step_groups), dirty = true;
          break;
        }
        case ActionKind::mode:
          mode = a.mode, dirty = true;
          break;
        case ActionKind::eye:
          eye.east_m = a.east_m, eye.north_m = a.north_m, eye.up_m = a.up_m, dirty = true;
          break;
        case ActionKind::heading:
          eye.heading_deg = a.value, dirty = true;
          break;
        case ActionKind::pitch:
          eye.pitch_deg = a.value, dirty = true;
          break;
        case ActionKind::forward:
          move_forward(a.value);
          break;
        case ActionKind::climb:
          eye.up_m += a.value, dirty = true;
          break;
        case ActionKind::channel:
          if (a.channel >= static_cast<int>(emulator->channels().size())) {
            throw ScriptError(where() + "there is no channel " + std::to_string(a.channel) +
                              " (the display has " + std::to_string(emulator->channels().size()) +
                              ")");
          }
          channel = a.channel;
          break;
        case ActionKind::view:
          visibility_view = a.visibility_view;
          break;
        case ActionKind::pick:
          if (a.channel >= static_cast<int>(emulator->channels().size())) {
            throw ScriptError(where() + "there is no channel " + std::to_string(a.channel));
          }
          last_pick = pick(a.channel, a.x_px, a.y_px);
          e.pick = last_pick;
          break;
        case ActionKind::screenshot:
          // Twice: Dear ImGui lays a window out from the frame before (its size, new content).
          draw();
          draw();
          e = screenshot(a.text);
          break;
        case ActionKind::play:
          playing = true;
          break;
        case ActionKind::pause:
          playing = false;
          break;
        case ActionKind::seek:
          t_s = a.value, dirty = true;
          break;
        case ActionKind::quit:
          break;
        case ActionKind::threshold_point:
        case ActionKind::threshold_remove:
        case ActionKind::threshold_add: {
          ensure_curve();
          std::vector<ThresholdPoint> points = curve->points();
          const auto n = static_cast<int>(points.size());
          if (a.kind != ActionKind::threshold_add && a.point > n) {
            throw ScriptError(where() + "the curve has control points 1.." + std::to_string(n));
          }
          std::string what;
          if (a.kind == ActionKind::threshold_point) {
            ThresholdPoint& p = points[static_cast<std::size_t>(a.point - 1)];
            what = "point " + std::to_string(a.point) + ": (" +
                   number_text(p.log10_background_cd_m2) + ", " +
                   number_text(p.log10_threshold_lx) + ") -> (" + number_text(a.log10_background) +
                   ", " + number_text(a.log10_threshold) + ")";
            p = {a.log10_background, a.log10_threshold};
          } else if (a.kind == ActionKind::threshold_remove) {
            what = "point " + std::to_string(a.point) + " removed";
            points.erase(points.begin() + (a.point - 1));
          } else {
            // In its place by B: the others keep their order.
            auto at = points.begin();
            while (at != points.end() && at->log10_background_cd_m2 < a.log10_background) ++at;
            what = "point added at (" + number_text(a.log10_background) + ", " +
                   number_text(a.log10_threshold) + ")";
            points.insert(at, {a.log10_background, a.log10_threshold});
          }
          e.error = edit_curve(std::move(points), what);
          break;
        }
        case ActionKind::light:
          e.error = edit_light_property(a.by_id, a.light_id,
                                        a.by_id ? LightKind::other : parse_light_kind(a.text),
                                        a.property, a.value);
          break;
        case ActionKind::undo:
          e.error = undo();
          break;
        case ActionKind::redo:
          e.error = redo();
          break;
        case ActionKind::save_threshold:
          e.error = save_threshold(a.text), e.path = a.text;
          break;
        case ActionKind::save_lights:
          e.error = save_lights(a.text), e.path = a.text;
          break;
        case ActionKind::load_threshold:
          e.error = load_threshold(a.text), e.path = a.text;
          break;
        case ActionKind::load_lights:
          e.error = load_lights(a.text), e.path = a.text;
          break;
        case ActionKind::dump_lights:
          update();
          e.path = a.text, e.verification = &verification;
          break;
      }
      update();
    } catch (const ScriptError&) {
      throw;
    } catch (const ViewerError&) {
      throw;
    } catch (const std::exception& ex) {
      throw ScriptError(where() + to_string(a.kind).data() + ": " + ex.what());
    }
    e.kind = a.kind, e.line = a.line, e.t_s = t_s, e.overlay = overlay;
    if (on_event) on_event(e);
  }
};

Viewer::Viewer(ViewerSetup setup, const WindowOptions& window) {
  if (setup.threshold == nullptr) throw std::invalid_argument("view: no threshold model");
  if (setup.channels < 1 || setup.channels > 8) {
    throw std::invalid_argument("view: 1..8 channels");
  }
  if (setup.inputs.fog) throw ViewerError(kLayeredFogRefused);
  s_ = std::make_unique<State>(std::move(setup), window);
}

Viewer::~Viewer() = default;

const GlWindow& Viewer::window() const {
  return s_->window;
}

const ThresholdModel& Viewer::threshold() const {
  return *s_->threshold;
}

Pick Viewer::pick(int channel, double x_px, double y_px) {
  return s_->pick(channel, x_px, y_px);
}

const Overlay& Viewer::overlay() {
  s_->update();
  return s_->overlay;
}

void Viewer::run(const std::optional<Script>& script,
                 const std::function<void(const ViewerEvent&)>& on_event,
                 const std::string& screenshot_at_end) {
  State& s = *s_;
  GLFWwindow* w = s.window.handle();
  const bool offscreen = !s.window.visible();
  std::size_t next = 0;
  auto last = Clock::now();
  const auto wall_start = Clock::now();
  while (!glfwWindowShouldClose(w)) {
    glfwPollEvents();
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    if (script) {
      if (next >= script->actions.size()) break;
      // Offscreen the clock jumps to the next action; in a window it runs in real time.
      const ScriptAction& a = script->actions[next];
      const double wall_t = std::chrono::duration<double>(now - wall_start).count();
      if (offscreen || wall_t >= a.t_s) {
        if (s.playing && a.t_s > s.t_s) s.t_s = a.t_s, s.dirty = true;
        s.apply(a, on_event, script->name);
        ++next;
        if (a.kind == ActionKind::quit) break;
        continue;
      }
    } else if (offscreen) {
      s.draw();  // one frame, for --screenshot
      break;
    }
    if (s.playing) {
      s.t_s += dt, s.dirty = true;
      const double d = s.timeline_duration();
      if (d > 0.0 && s.t_s > d) s.t_s = d, s.playing = false;
    }
    s.draw();
    glfwSwapBuffers(w);
    if (!s.playing && !s.dirty) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!screenshot_at_end.empty()) {
    ScriptAction a;
    a.kind = ActionKind::screenshot, a.text = screenshot_at_end;
    s.apply(a, on_event, "--screenshot");
  }
}

}  // namespace caligo::viewer
