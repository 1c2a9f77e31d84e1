#include "caligo/emulator/display_emulation.hpp"

#include "caligo/raster/dither.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace caligo::emulator {

VideoDecoder::VideoDecoder(const raster::DisplayProfile& display) {
  // The dither's own tables (raster/src/dither.cpp): code c is the light of drive c / 255.
  for (int k = 0; k < 3; ++k) {
    const raster::Eotf& eotf = display.channel_eotf(k);
    for (int c = 0; c < 256; ++c) {
      table_[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)] =
          static_cast<float>(eotf.luminance(c / 255.0).value());
    }
  }
  const ColourSpace space = display.colour_space();
  const raster::VideoColourMap map = raster::VideoColourMap::of(space);
  grey_is_neutral_ = map.neutral_is_grey && !display.channel_eotfs.has_value();
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    to_x_[i] = space.rgb_to_xyz[k][0];
    to_y_[i] = space.rgb_to_xyz[k][1];
    to_z_[i] = space.rgb_to_xyz[k][2];
  }
  const glm::dvec3 white = raster::chroma_white();
  white_x_ = white.x, white_z_ = white.z;
}

namespace {

// Splits [0, n) into `threads` contiguous parts, the first run here; each index is touched by
// one thread only, so the result does not depend on the count.
template <class F>
void split_rows(std::size_t n, int threads, const F& run) {
  if (threads < 1 || threads > 64) throw std::invalid_argument("emulator: threads in 1..64");
  if (threads == 1 || n < 65536) {
    run(std::size_t{0}, n);
    return;
  }
  const auto t = static_cast<std::size_t>(threads);
  const std::size_t per = (n + t - 1) / t;
  std::vector<std::jthread> workers;
  workers.reserve(t - 1);
  for (std::size_t k = 1; k < t; ++k) {
    const std::size_t b = std::min(n, per * k);
    workers.emplace_back(run, b, std::min(n, b + per));
  }
  run(std::size_t{0}, std::min(n, per));
}

}  // namespace

void VideoDecoder::decode(std::span<const std::uint8_t> video, raster::HdrFrame& out,
                          int threads) const {
  run(video, out, false, threads);
}

void VideoDecoder::accumulate(std::span<const std::uint8_t> video, raster::HdrFrame& sum,
                              int threads) const {
  run(video, sum, true, threads);
}

void VideoDecoder::run(std::span<const std::uint8_t> video, raster::HdrFrame& out, bool add,
                       int threads) const {
  const auto w = static_cast<std::size_t>(out.width());
  const auto h = static_cast<std::size_t>(out.height());
  if (video.size() != 3 * w * h) {
    throw std::invalid_argument(
        "emulator: the video (3 bytes a pixel) and the frame differ in size");
  }
  if (!add) out.clear_colour();
  // Rows with colour, found by the threads (each its own rows), marked in the frame after.
  std::vector<std::uint8_t> coloured(h, 0);
  const std::span<float> lum = out.luminance();
  // The chroma planes exist before the threads write into their rows.
  std::span<float> cx = out.chroma_x_for_rows(0, 0), cz = out.chroma_z_for_rows(0, 0);
  split_rows(h * w, threads, [&](std::size_t b, std::size_t e) {
    // Whole rows: [b, e) split on row boundaries below.
    const std::size_t r0 = (b + w - 1) / w, r1 = e == h * w ? h : (e + w - 1) / w;
    for (std::size_t y = r0; y < r1; ++y) {
      const std::uint8_t* px = &video[3 * w * y];
      float* l = &lum[w * y];
      bool any = false;
      for (std::size_t x = 0; x < w; ++x) {
        const std::uint8_t r = px[3 * x], g = px[3 * x + 1], bl = px[3 * x + 2];
        if (grey_is_neutral_ && r == g && g == bl) {
          l[x] = add ? l[x] + table_[0][r] : table_[0][r];
          continue;
        }
        const double v[3] = {table_[0][r], table_[1][g], table_[2][bl]};
        const double yy = to_y_[0] * v[0] + to_y_[1] * v[1] + to_y_[2] * v[2];
        const double xx = to_x_[0] * v[0] + to_x_[1] * v[1] + to_x_[2] * v[2];
        const double zz = to_z_[0] * v[0] + to_z_[1] * v[1] + to_z_[2] * v[2];
        const auto fy = static_cast<float>(yy);
        const auto fx = static_cast<float>(xx - white_x_ * yy);
        const auto fz = static_cast<float>(zz - white_z_ * yy);
        if (add) {
          l[x] += fy, cx[w * y + x] += fx, cz[w * y + x] += fz;
        } else {
          l[x] = fy, cx[w * y + x] = fx, cz[w * y + x] = fz;
        }
        any = true;
      }
      coloured[y] = any ? 1 : 0;
    }
  });
  for (std::size_t y = 0; y < h; ++y) {
    if (coloured[y] != 0) {
      (void)out.chroma_x_for_rows(static_cast<int>(y), static_cast<int>(y) + 1);
    }
  }
}

firmware::BeamModel beam_model_of(const calligraphic::CalligraphicProjector& p) {
  p.validate();
  firmware::BeamModel m;
  if (p.slew.size() > static_cast<std::size_t>(firmware::BeamModel::kMaxSlewPoints) ||
      p.current_levels.size() > static_cast<std::size_t>(firmware::BeamModel::kMaxLevels)) {
    throw calligraphic::ProjectorError(
        "projector: the firmware holds at most 16 slew points and 64 current levels");
  }
  m.slew_points = static_cast<int>(p.slew.size());
  for (std::size_t i = 0; i < p.slew.size(); ++i) {
    m.slew_distance[i] = p.slew[i].first;
    m.slew_s[i] = p.slew[i].second;
  }
  m.settle_s = p.settle_s;
  m.dwell_quantum_s = p.dwell_quantum_s;
  // The same whole quanta the host's model allows (projector.cpp: min_energy, max_energy).
  m.dwell_min_quanta =
      static_cast<std::uint32_t>(std::ceil(p.dwell_min_s / p.dwell_quantum_s - 1e-9));
  m.dwell_max_quanta =
      static_cast<std::uint32_t>(std::floor(p.dwell_max_s / p.dwell_quantum_s + 1e-9));
  m.levels = static_cast<int>(p.current_levels.size());
  for (std::size_t i = 0; i < p.current_levels.size(); ++i)
    m.current_levels[i] = p.current_levels[i];
  m.illuminance_lx_per_current_second = p.illuminance_lx_per_current_second;
  m.colour = p.primaries.has_value();
  m.gun_luminance = p.gun_luminance();
  return m;
}

BeamEmulator::BeamEmulator(const calligraphic::CalligraphicProjector& projector, int width_px,
                           int height_px, double horizontal_fov_deg, double vertical_fov_deg)
    : projector_(projector), width_(width_px), height_(height_px) {
  projector_.validate();
  if (projector_.primaries) guns_ = ColourSpace::of(*projector_.primaries);
  const raster::HdrFrame geometry(width_px, height_px, horizontal_fov_deg, vertical_fov_deg);
  const double rad_per_px = geometry.pixel_angle().value();
  constexpr double kArcminRad = 3.14159265358979323846 / (180.0 * 60.0);
  spots_.reserve(projector_.current_levels.size());
  for (const double current : projector_.current_levels) {
    const double fwhm_px = projector_.spot_fwhm_arcmin(current) * kArcminRad / rad_per_px;
    const double sigma = fwhm_px / 2.3548200450309493;
    const int radius = std::clamp(static_cast<int>(std::ceil(4.0 * sigma)), 1, 256);
    spots_.emplace_back(sigma, radius);
  }
}

const raster::PointSpreadProfile& BeamEmulator::spot(std::uint8_t level) const {
  return spots_.at(std::min<std::size_t>(level, spots_.size() - 1));
}

raster::Chroma BeamEmulator::chroma(const std::array<std::uint16_t, 3>& gun) const {
  constexpr std::array<std::uint16_t, 3> kWhite{protocol::kFullGun, protocol::kFullGun,
                                                protocol::kFullGun};
  if (!guns_ || (gun == kWhite && guns_->primaries.white == kD65)) return {};
  return raster::Chroma::of(calligraphic::guns_colour(*guns_, gun));
}

Landing BeamEmulator::landing(std::int16_t dac_x, std::int16_t dac_y) const {
  // d = offset + scale n (1 + k1 r² + k2 r⁴): u = (d - offset) / scale = n f(r), |u| = r f(r).
  const double ux = (dac_x / 32767.0 - projector_.offset_x) / projector_.scale_x;
  const double uy = (dac_y / 32767.0 - projector_.offset_y) / projector_.scale_y;
  const double rho = std::hypot(ux, uy);
  double nx = ux, ny = uy;
  if (rho > 0.0 && (projector_.k1 != 0.0 || projector_.k2 != 0.0)) {
    const double k1 = projector_.k1, k2 = projector_.k2;
    double r = rho;
    for (int i = 0; i < 50; ++i) {
      const double r2 = r * r;
      const double f = r * (1.0 + k1 * r2 + k2 * r2 * r2) - rho;
      const double df = 1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2;
      if (!(std::fabs(df) > 1e-12)) break;
      const double step = f / df;
      r -= step;
      if (std::fabs(step) < 1e-15) break;
    }
    nx = ux * r / rho;
    ny = uy * r / rho;
  }
  // The host's map from pixels (calligraphic/src/display_list.cpp): n = 2x / W - 1, 1 - 2y / H.
  return {(nx + 1.0) * 0.5 * width_, (1.0 - ny) * 0.5 * height_};
}

BeamFieldReport BeamEmulator::accumulate(std::span<const firmware::BeamCommand> commands,
                                         const firmware::BeamSequencer& sequencer, double budget_s,
                                         raster::HdrFrame& frame) const {
  if (frame.width() != width_ || frame.height() != height_) {
    throw std::invalid_argument("emulator: the beam's frame is not the channel's size");
  }
  BeamFieldReport r;
  r.budget_s = budget_s;
  r.used_s = sequencer.used_ns() * 1e-9;
  r.not_run = sequencer.not_run();
  r.overrun = sequencer.overrun();
  // The beam starts the field parked (deflection 0, 0) and follows every command, blanked while
  // it slews; during a dwell it is where the step response has it: the target plus the residual
  // of the move, r(t) times (target - start), t from the slew's end (linear in pixels: a move's
  // residual is a small fraction of it).
  const calligraphic::StepResponse& response = projector_.step_response;
  Landing from = landing(0, 0);
  for (const firmware::BeamCommand& c : commands) {
    const Landing at = landing(c.x, c.y);
    const double move_x = at.x_px - from.x_px, move_y = at.y_px - from.y_px;
    from = at;
    if (!c.lit) continue;
    ++r.points;
    r.energy_lx += c.energy_lx;
    const raster::PointSpreadProfile& profile = spot(c.current_level);
    const raster::Chroma colour = chroma(c.gun);
    // The largest residual over the dwell is at most overshoot e^(-settle / decay) of the move.
    const double move_px = std::hypot(move_x, move_y);
    const double reach_px =
        response.overshoot == 0.0
            ? 0.0
            : response.overshoot * std::exp(-c.settle_ns * 1e-9 / response.decay_s) * move_px;
    if (reach_px < kSettledPx) {
      r.landed_lx +=
          raster::splat(frame, at.x_px, at.y_px, Lux(c.energy_lx), profile, colour).value();
      continue;
    }
    // Still ringing: the dwell in equal parts, each part's energy where the beam is at its middle
    // (a part spans at most a few tenths of a pixel of the beam's path and a tenth of a ring).
    const double dwell_s = c.dwell_ns * 1e-9;
    const int by_reach = static_cast<int>(std::ceil(4.0 * reach_px));
    const int by_ring = static_cast<int>(std::ceil(10.0 * response.ring_hz * dwell_s));
    const int parts = std::clamp(std::max(by_reach, by_ring), 2, kMaxDwellParts);
    ++r.ringing_dwells;
    const double part_lx = c.energy_lx / parts;
    for (int k = 0; k < parts; ++k) {
      const double t = c.settle_ns * 1e-9 + (k + 0.5) * dwell_s / parts;
      const double rho = response.residual(t);
      r.landed_lx += raster::splat(frame, at.x_px + rho * move_x, at.y_px + rho * move_y,
                                   Lux(part_lx), profile, colour)
                         .value();
    }
  }
  return r;
}

BeamFieldReport BeamEmulator::accumulate_dac(std::span<const calligraphic::DacPoint> field,
                                             const calligraphic::DacFieldConverter& dac,
                                             raster::HdrFrame& frame) const {
  if (frame.width() != width_ || frame.height() != height_) {
    throw std::invalid_argument("emulator: the beam's frame is not the channel's size");
  }
  const calligraphic::DacModel& m = dac.model();
  BeamFieldReport r;
  r.budget_s = r.used_s = static_cast<double>(field.size()) / m.point_rate_pps;
  const std::size_t n = field.size();
  const std::size_t d = n == 0 ? 0 : m.blanking_delay_points() % n;
  const auto drive_of = [&](std::size_t k) -> const calligraphic::DacPoint& {
    return field[(k + n - d) % n];
  };
  const auto lit = [](const calligraphic::DacPoint& p) { return (p.r | p.g | p.b) != 0; };
  const auto deflection_code = [](std::int16_t v, double scale) {
    return static_cast<std::int16_t>(
        std::clamp(std::round(static_cast<double>(v) / scale), -32768.0, 32767.0));
  };
  for (std::size_t k = 0; k < n;) {
    const calligraphic::DacPoint& drive = drive_of(k);
    if (!lit(drive)) {
      ++k;
      continue;
    }
    // The run: the same position and drive.
    const double point_lx = dac.energy(drive);
    double energy = 0.0;
    std::size_t j = k;
    const auto same_drive = [&](const calligraphic::DacPoint& p) {
      return p.r == drive.r && p.g == drive.g && p.b == drive.b && p.i == drive.i;
    };
    while (j < n && field[j].x == field[k].x && field[j].y == field[k].y &&
           same_drive(drive_of(j))) {
      energy += point_lx;
      ++j;
    }
    const Landing at =
        landing(deflection_code(field[k].x, m.x_scale), deflection_code(field[k].y, m.y_scale));
    const double level = static_cast<double>(std::max({drive.r, drive.g, drive.b})) / 65535.0;
    const auto& levels = projector_.current_levels;
    std::size_t current = 0;
    while (current + 1 < levels.size() && levels[current + 1] <= level) ++current;
    const std::uint16_t top = std::max({drive.r, drive.g, drive.b});
    const auto share = [&](std::uint16_t v) {
      return static_cast<std::uint16_t>(std::lround(65535.0 * v / top));
    };
    const raster::Chroma colour = chroma({share(drive.r), share(drive.g), share(drive.b)});
    ++r.points;
    r.energy_lx += energy;
    r.landed_lx += raster::splat(frame, at.x_px, at.y_px, Lux(energy),
                                 spot(static_cast<std::uint8_t>(current)), colour)
                       .value();
    k = j;
  }
  return r;
}

DacFieldRecorder::DacFieldRecorder(const calligraphic::DacModel& dac,
                                   const calligraphic::CalligraphicProjector& projector,
                                   const Channel& channel)
    : converter_(dac, projector),
      beam_(projector, channel.width_px, channel.height_px, channel.horizontal_fov_deg,
            channel.vertical_fov_deg),
      channel_(channel),
      field_points_(dac.points_per_field()),
      ring_(2 * dac.points_per_field()) {}

void DacFieldRecorder::played(const calligraphic::DacPoint& p) {
  ring_[count_ % ring_.size()] = p;
  ++count_;
}

raster::HdrFrame DacFieldRecorder::composite(BeamFieldReport* report) const {
  raster::HdrFrame frame(channel_.width_px, channel_.height_px, channel_.horizontal_fov_deg,
                         channel_.vertical_fov_deg);
  frame.fill(CandelaPerM2(0.0));
  if (!has_field()) return frame;
  // The last whole field: [(m - 1) N, m N) with m N the last multiple of N played.
  const std::uint64_t end = count_ / field_points_ * field_points_;
  std::vector<calligraphic::DacPoint> field(field_points_);
  for (std::size_t k = 0; k < field_points_; ++k) {
    field[k] = ring_[(end - field_points_ + k) % ring_.size()];
  }
  const BeamFieldReport r = beam_.accumulate_dac(field, converter_, frame);
  if (report != nullptr) *report = r;
  return frame;
}

}  // namespace caligo::emulator
