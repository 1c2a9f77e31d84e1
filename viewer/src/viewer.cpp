#include "caligo/viewer/viewer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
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
#include "shaders.hpp"

namespace caligo::viewer {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = kPi / 180.0;

GLuint compile_program(std::string_view vs_name, std::string_view fs_name) {
  const auto one = [](GLenum type, std::string_view name) {
    const std::string_view text = shader_source(name);
    const GLuint s = glCreateShader(type);
    const char* src = text.data();
    const auto len = static_cast<GLint>(text.size());
    glShaderSource(s, 1, &src, &len);
    glCompileShader(s);
    GLint ok = GL_FALSE;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[2048] = {};
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw ViewerError("view: shader " + std::string(name) + " does not compile: " + log);
    }
    return s;
  };
  const GLuint vs = one(GL_VERTEX_SHADER, vs_name), fs = one(GL_FRAGMENT_SHADER, fs_name);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) throw ViewerError("view: the preview shaders do not link");
  return p;
}

GLuint float_texture(int w, int h) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, w, h, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

}  // namespace

struct Viewer::State {
  ViewerSetup setup;
  GlWindow window;
  emulator::HybridEmulator emulator;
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
        emulator(setup.scene, raster::display_channels(setup.display, setup.channels),
                 setup.display, setup.projector, *setup.threshold, emulator_options(setup)),
        base(setup.inputs),
        eye(setup.eye),
        mode(setup.mode) {
    // Every mode's host renders its surfaces alike (the modes differ in their lights, which the
    // GPU path is given): one GPU path serves them all.
    gpu = std::make_unique<GpuRasterPath>(emulator.host(mode).renderer(), emulator.channels());
    glGenVertexArrays(1, &vao);
    preview_prog = compile_program("preview.vert", "preview.frag");
    for (const Channel& c : emulator.channels()) {
      luminance_tex.push_back(float_texture(c.width_px, c.height_px));
      visibility_tex.push_back(float_texture(c.width_px, c.height_px));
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

  // Recomputes the frame when something it depends on changed. Throws what resolve_conditions
  // throws for a setting no atmosphere gives.
  void update() {
    if (!dirty) return;
    const auto t0 = Clock::now();
    const ConditionInputs in = host::inputs_at(base, setup.timeline, t_s);
    conditions = resolve_conditions(setup.scene, *setup.threshold, in);
    frame = emulator.emulate(conditions, eye, mode, frame_number, gpu.get());
    verification = emulator::verify_mode(frame, *setup.threshold);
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
    const Channel& ch = emulator.channels()[static_cast<std::size_t>(channel_index)];
    const double arcmin_per_px = ch.horizontal_fov_deg * 60.0 / ch.width_px;
    p.fwhm_arcmin = 2.3548200450309493 * found_d->sigma_px * arcmin_per_px;
    if (found_d->path == DisplayPath::calligraphic) {
      for (const calligraphic::FieldPoint& fp :
           frame.channels[static_cast<std::size_t>(channel_index)].field.points) {
        if (fp.light_id == found->id) {
          p.dwell_s = fp.beam.dwell_quanta * emulator.projector(mode).dwell_quantum_s;
        }
      }
    }
    return p;
  }

  // The channels' rectangles in the window's framebuffer (x, y from the bottom-left, w, h).
  std::vector<std::array<int, 4>> layout(int fb_w, int fb_h) const {
    std::vector<std::array<int, 4>> out;
    const auto n = static_cast<int>(emulator.channels().size());
    const int shown = channel < 0 ? n : 1;
    const Channel& c = emulator.channels().front();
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
      const Channel& c = emulator.channels()[k];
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
    for (const Channel& c : emulator.channels()) names += c.name + '\0';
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

  double timeline_duration() const {
    if (setup.timeline.duration_s) return *setup.timeline.duration_s;
    return setup.timeline.keys.empty() ? 0.0 : setup.timeline.keys.back().t_s;
  }

  // Keys: W/S forward and back (10 m, shift 100 m), A/D heading, R/F up and down (1 m),
  // arrows up/down pitch, space play/pause, V false colour, 0 all channels, 1-9 one channel.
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
      if (pressed(GLFW_KEY_0 + k) && k <= static_cast<int>(emulator.channels().size()))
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
    keys();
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
          if (a.channel >= static_cast<int>(emulator.channels().size())) {
            throw ScriptError(where() + "there is no channel " + std::to_string(a.channel) +
                              " (the display has " + std::to_string(emulator.channels().size()) +
                              ")");
          }
          channel = a.channel;
          break;
        case ActionKind::view:
          visibility_view = a.visibility_view;
          break;
        case ActionKind::pick:
          if (a.channel >= static_cast<int>(emulator.channels().size())) {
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
  s_ = std::make_unique<State>(std::move(setup), window);
}

Viewer::~Viewer() = default;

const GlWindow& Viewer::window() const {
  return s_->window;
}

Pick Viewer::pick(int channel, double x_px, double y_px) {
  return s_->pick(channel, x_px, y_px);
}

const Overlay& Viewer::overlay() {
  s_->update();
  return s_->overlay;
}

void Viewer::run(const std::optional<Script>& script,
                 const std::function<void(const ViewerEvent&)>& on_event) {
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
}

}  // namespace caligo::viewer
