// The emulated laser DACs (firmware_stubs: Ether Dream, Helios) as `caligo projectord` reports
// them: their counters in the one vocabulary (core/result.hpp), and what one drew, its last whole
// field through the beam emulator (`--composite-out`, docs/ether-dream.md, docs/helios.md).
#pragma once

#include <string>

#include "caligo/calligraphic/dac.hpp"
#include "caligo/calligraphic/projector.hpp"
#include "caligo/core/result.hpp"
#include "caligo/core/view.hpp"
#include "caligo/emulator/display_emulation.hpp"
#include "caligo/firmware/ether_dream_dac.hpp"
#include "caligo/firmware/helios_dac.hpp"

namespace caligo::emulator {

// points_received, points_played, point_rate_pps, underruns, overflows, naks, emergency_stops,
// invalid_bytes.
Result ether_dream_dac_result(const firmware::EtherDreamDac& dac);

// name, frames_received, points_received, points_played, point_rate_pps, underruns (0: a Helios
// plays its frame again while no other has come), overflows (frames refused), bad_frames, naks and
// emergency_stops (0: it has neither), status_polls, stops — the Ether Dream's keys where they
// mean the same.
Result helios_dac_result(const firmware::HeliosDac& dac);

// The beam a DAC played, field by field, on the channel the display gives it.
class DacComposite {
 public:
  DacComposite(const calligraphic::DacModel& dac,
               const calligraphic::CalligraphicProjector& projector, const Channel& channel)
      : recorder_(dac, projector, channel) {}

  // The hooks the DAC servers take (firmware::serve_ether_dream, serve_helios), `this` their
  // context.
  static void played_ether_dream(void* composite, const protocol::ether_dream::Point& p);
  static void played_helios(void* composite, const protocol::helios::Point& p);
  // A new stream (a new host): its fields count from here.
  void restart() { recorder_.restart(); }

  // Writes the last whole field as OpenEXR (beam.X, beam.Y, beam.Z: cd/m² at the eye; black when
  // no whole field was played) and returns composite_field, composite_spots,
  // composite_energy_lx, composite_landed_lx. raster::ImageError when the file cannot be written.
  [[nodiscard]] Result write(const std::string& path) const;

 private:
  DacFieldRecorder recorder_;
};

}  // namespace caligo::emulator
