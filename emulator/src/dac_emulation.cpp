#include "caligo/emulator/dac_emulation.hpp"

#include <vector>

#include "caligo/host/helios_link.hpp"
#include "caligo/raster/image_io.hpp"

namespace caligo::emulator {

Result ether_dream_dac_result(const firmware::EtherDreamDac& dac) {
  const firmware::EtherDreamDacCounters& c = dac.counters();
  Result out;
  out["points_received"] = c.points_received;
  out["points_played"] = c.points_played;
  out["point_rate_pps"] = dac.last_point_rate();
  out["underruns"] = c.underruns;
  out["overflows"] = c.overflows;
  out["naks"] = c.naks;
  out["emergency_stops"] = c.emergency_stops;
  out["invalid_bytes"] = c.invalid_bytes;
  return out;
}

Result helios_dac_result(const firmware::HeliosDac& dac) {
  const firmware::HeliosDacCounters& c = dac.counters();
  Result out;
  out["name"] = dac.name();
  out["frames_received"] = c.frames_received;
  out["points_received"] = c.points_received;
  out["points_played"] = c.points_played;
  out["point_rate_pps"] = dac.point_rate();
  out["underruns"] = 0;
  out["overflows"] = c.frames_refused;
  out["bad_frames"] = c.bad_frames;
  out["naks"] = 0;
  out["emergency_stops"] = 0;
  out["status_polls"] = c.status_polls;
  out["stops"] = c.stops;
  return out;
}

void DacComposite::played_ether_dream(void* composite, const protocol::ether_dream::Point& p) {
  static_cast<DacComposite*>(composite)->recorder_.played({p.x, p.y, p.r, p.g, p.b, p.i});
}

void DacComposite::played_helios(void* composite, const protocol::helios::Point& p) {
  static_cast<DacComposite*>(composite)->recorder_.played(host::from_helios(p));
}

Result DacComposite::write(const std::string& path) const {
  BeamFieldReport r;
  const raster::HdrFrame frame = recorder_.composite(&r);
  std::vector<float> x(frame.luminance().size()), z(frame.luminance().size());
  frame.tristimulus_xz(x, z);
  const raster::ExrLayer layers[] = {{"beam.X", x}, {"beam.Y", frame.luminance()}, {"beam.Z", z}};
  const std::vector<raster::ExrNamedAttribute> attrs = {
      {"caligo.units", std::string("cd/m2 at the eye")},
      {"caligo.source", std::string("the laser DAC's last whole field played")}};
  raster::write_exr(path, frame.width(), frame.height(), layers, attrs);
  Result out;
  out["composite_field"] = recorder_.has_field();
  out["composite_spots"] = r.points;
  out["composite_energy_lx"] = r.energy_lx;
  out["composite_landed_lx"] = frame.excess_illuminance(CandelaPerM2(0.0)).value();
  return out;
}

}  // namespace caligo::emulator
