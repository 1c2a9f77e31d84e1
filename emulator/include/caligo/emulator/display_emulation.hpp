// The two halves of the emulated hybrid display, each turning what its projector is sent into
// the luminance (cd/m²) the pilot's eye receives:
//   raster: 8-bit RGB video through each channel's EOTF and the display's primaries, into XYZ
//     (luminance Y and chroma);
//   calligraphic: the beam commands the firmware's sequencer emits for a field — blanked moves,
//     then a dwell at a beam current — each dwell's time-averaged illuminance E = k I t spread
//     over the spot of its current (a Gaussian of the projector's FWHM by current), landing where
//     the deflection amplifiers put the beam (the inverse of the projector's geometry), in the
//     colour its guns make (the projector's primaries; white without them).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/view.hpp"
#include "caligo/firmware/beam_sequencer.hpp"
#include "caligo/raster/display.hpp"
#include "caligo/raster/framebuffer.hpp"

namespace caligo::emulator {

// 8-bit RGB video (3 bytes a pixel) to what the eye receives, in the frame's XYZ (luminance Y
// and the chroma planes, framebuffer.hpp): code c of channel k shows v = L_k(c / 255), the light
// the dither aimed with, and the channels' values v add up through the display's RGB → XYZ
// matrix. A grey pixel (R = G = B) of a display whose channels share the EOTF and whose white is
// D65 shows L(c) itself, neutral.
class VideoDecoder {
 public:
  explicit VideoDecoder(const raster::DisplayProfile& display);
  // The luminance of a grey code.
  [[nodiscard]] float luminance(std::uint8_t code) const { return table_[0][code]; }
  // `out` must have the video's pixels (std::invalid_argument). Rows are split between `threads`
  // (1..64); every pixel is the same arithmetic, so the result does not depend on the count.
  void decode(std::span<const std::uint8_t> video, raster::HdrFrame& out, int threads = 1) const;
  // Adds the decoded video to `sum` (the same size), for averages over fields.
  void accumulate(std::span<const std::uint8_t> video, raster::HdrFrame& sum,
                  int threads = 1) const;

 private:
  std::array<std::array<float, 256>, 3> table_{};
  bool grey_is_neutral_ = true;
  std::array<double, 3> to_x_{}, to_y_{}, to_z_{};
  double white_x_ = 0.0, white_z_ = 0.0;
  void run(std::span<const std::uint8_t> video, raster::HdrFrame& out, bool add, int threads) const;
};

// The projector as its firmware holds it, from the host's description of the same projector.
// ProjectorError when it does not fit the firmware's tables (at most 16 slew points, 64 levels).
firmware::BeamModel beam_model_of(const calligraphic::CalligraphicProjector& projector);

// What a field's beam executed.
struct BeamFieldReport {
  double budget_s = 0.0;
  double used_s = 0.0;             // park to park, as the sequencer ran it
  std::size_t points = 0;          // lit dwells drawn
  std::size_t not_run = 0;         // commands cut at the budget
  bool overrun = false;            // the list did not fit its budget
  double energy_lx = 0.0;          // Σ k I t of the dwells drawn
  double landed_lx = 0.0;          // of that, what fell inside the frame
  std::size_t ringing_dwells = 0;  // dwells begun before the deflection had settled
};

struct Landing {
  double x_px = 0.0, y_px = 0.0;  // from the channel's top-left corner, pixel centres at +0.5
};

class BeamEmulator {
 public:
  // The channel's frame geometry (size and fields of view) fixes the spots' size in pixels.
  BeamEmulator(const calligraphic::CalligraphicProjector& projector, int width_px, int height_px,
               double horizontal_fov_deg, double vertical_fov_deg);

  // Where the beam lands for DAC codes (x, y): the projector's deflection map inverted — the
  // radial polynomial by Newton's method, exact to 1e-12 of the deflection range.
  [[nodiscard]] Landing landing(std::int16_t dac_x, std::int16_t dac_y) const;
  // The spot of a current level, as a profile in pixels (truncated at 4 sigma, at least 1 px).
  [[nodiscard]] const raster::PointSpreadProfile& spot(std::uint8_t current_level) const;
  // The chroma in the frame of what the guns make at these shares of the beam
  // (calligraphic::guns_colour; neutral for every gun full on a D65 white).
  [[nodiscard]] raster::Chroma chroma(const std::array<std::uint16_t, 3>& gun) const;

  // Adds a field's dwells to `frame` (cd/m², the channel's geometry): each lit command's
  // energy over its spot at its landing, Σ ΔL Ω = E exactly except what falls off the frame.
  // Where the projector's step response still rings when the dwell starts (more than
  // kSettledPx), the dwell's energy follows the beam's path: the dwell in up to kMaxDwellParts
  // parts, each at the beam's position then. One thread, in command order: the same bits every
  // run.
  static constexpr double kSettledPx = 0.01;
  static constexpr int kMaxDwellParts = 64;
  BeamFieldReport accumulate(std::span<const firmware::BeamCommand> commands,
                             const firmware::BeamSequencer& sequencer, double budget_s,
                             raster::HdrFrame& frame) const;

  // A laser DAC's field (calligraphic/dac.hpp) as the DAC draws it, drawn again and again: the
  // light at point k is the drive sent blanking-delay points before it (around the field), its
  // energy (DacFieldConverter::energy) over the spot of the current level nearest below its drive,
  // where the point's position lands — the DAC's coordinates back through the [dac] scale to
  // the deflection, then this projector's geometry inverted. A run of lit points at one place is
  // one splat. In point order: the same bits every run.
  BeamFieldReport accumulate_dac(std::span<const calligraphic::DacPoint> field,
                                 const calligraphic::DacFieldConverter& dac,
                                 raster::HdrFrame& frame) const;

 private:
  calligraphic::CalligraphicProjector projector_;
  std::optional<ColourSpace> guns_;  // the guns' colour space, when the projector has colour
  int width_, height_;
  std::vector<raster::PointSpreadProfile> spots_;  // by current level
};

// What a laser DAC drew, for its emulation (`caligo projectord --etherdream/--helios
// --composite-out`): the points it played, kept for the last two fields of the model's length,
// and the last whole field (fields counted from the stream's start, as the host streams them)
// composited by the beam emulator on a black frame of the channel's geometry.
class DacFieldRecorder {
 public:
  DacFieldRecorder(const calligraphic::DacModel& dac,
                   const calligraphic::CalligraphicProjector& projector, const Channel& channel);
  // A point played (the DAC's units brought to DacPoint's: dac.hpp).
  void played(const calligraphic::DacPoint& p);
  // The stream began again (a prepare): its fields count from here.
  void restart() { count_ = 0; }
  [[nodiscard]] bool has_field() const { return count_ >= field_points_; }
  // The beam of the last whole field played, in cd/m² at the eye (black without it).
  [[nodiscard]] raster::HdrFrame composite(BeamFieldReport* report = nullptr) const;

 private:
  calligraphic::DacFieldConverter converter_;
  BeamEmulator beam_;
  Channel channel_;
  std::size_t field_points_;
  std::vector<calligraphic::DacPoint> ring_;  // two fields
  std::uint64_t count_ = 0;                   // points played since the stream began
};

}  // namespace caligo::emulator
