// X-Plane's airport data, `apt.dat` (versions 850 to 1200; the format FlightGear ships too):
// a streaming reader of the rows that light an airport (docs/apt-dat.md lists them and what each
// field means). Files are read plain or gzip-compressed (zlib), a buffer at a time; an airport's
// rows are parsed only when it is asked for, so finding one airport in the world's file is a scan
// of its header rows.
//
// Errors: AptDatError, its message `file:line: what` (the row, the field and the value).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace caligo::airports {

class AptDatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LatLon {
  double lat_deg = 0.0, lon_deg = 0.0;
};

// One end of a land runway (row 100's per-end fields, in the file's order).
struct AptRunwayEnd {
  std::string designator;  // "16L"
  LatLon position;         // the runway's end (not the displaced threshold)
  double displaced_threshold_m = 0.0;
  double blast_pad_m = 0.0;
  int markings = 0;           // 0 none, 1 visual, 2 non-precision, 3 precision, 4.. UK/EASA
  int approach_lighting = 0;  // 0 none, 1 ALSF-I, 2 ALSF-II, 3 Calvert, 4 Calvert II/III,
                              // 5 SSALR, 6 SSALF, 7 SALS, 8 MALSR, 9 MALSF, 10 MALS,
                              // 11 ODALS, 12 RAIL
  bool touchdown_zone_lights = false;
  int reil = 0;  // 0 none, 1 omnidirectional, 2 unidirectional
};

// A land runway (row 100).
struct AptRunway {
  double width_m = 0.0;
  int surface = 0;  // 1 asphalt, 2 concrete, 3 turf, ... (1200: 20-38, 50-57 as well)
  int shoulder = 0;
  double smoothness = 0.0;
  bool centreline_lights = false;
  int edge_lights = 0;  // 0 none, 1 LIRL, 2 MIRL, 3 HIRL
  bool distance_signs = false;
  std::array<AptRunwayEnd, 2> ends;
  std::size_t line = 0;  // where the row is, for messages
};

// A lighting object (row 21).
struct AptLightingObject {
  LatLon position;
  int type = 0;  // 1 VASI, 2 PAPI-4L, 3 PAPI-4R, 4 Space Shuttle PAPI, 5 tri-colour VASI,
                 // 6 runway guard ("wig-wag")
  double orientation_deg = 0.0;  // true heading of the approach it serves
  double glide_path_deg = 0.0;
  std::string runway;  // the runway end it is associated with
  std::string description;
  std::size_t line = 0;
};

// An aerodrome beacon (row 18).
struct AptBeacon {
  LatLon position;
  int type = 0;  // 0 none, 1 white-green (land), 2 white-yellow (seaplane), 3 green-yellow-white
                 // (heliport), 4 white-white-green (military)
  std::string name;
  std::size_t line = 0;
};

// A node of a pavement, line or boundary (rows 111-116). The attributes apply to the segment
// that leaves the node.
struct AptNode {
  LatLon position;
  std::optional<LatLon> control;  // a Bezier node's control point (rows 112, 114, 116)
  int line_type = 0;              // painted line, 1-99
  int lighting = 0;               // 101-108 (docs/apt-dat.md), 0 none
};

// A chain of nodes: closed (ended by 113/114) or open (ended by 115/116).
struct AptChain {
  std::vector<AptNode> nodes;
  bool closed = false;
};

// A pavement (110), linear feature (120) or boundary (130) and its chains.
struct AptFeature {
  int row_code = 120;
  std::string name;
  std::vector<AptChain> chains;
  std::size_t line = 0;
};

struct AptAirport {
  int row_code = 1;  // 1 land airport, 16 seaplane base, 17 heliport
  double elevation_ft = 0.0;
  std::string icao;
  std::string name;
  std::optional<LatLon> datum;  // metadata rows 1302 datum_lat / datum_lon (1100 and later)
  std::vector<AptRunway> runways;
  std::vector<AptLightingObject> lighting_objects;
  std::vector<AptBeacon> beacons;
  std::vector<AptFeature> features;
  std::size_t line = 0;
  std::size_t water_runways = 0;  // rows 101, counted, not lit here
  std::vector<LatLon> helipads;   // rows 102's centres (not lit here: they place a heliport)

  // The airport's reference point: the datum when the file gives one, else the mean of its land
  // runways' ends, else of its helipads; none for an airport without any.
  [[nodiscard]] std::optional<LatLon> reference() const;
};

// The versions the reader takes (the second line's first number).
inline constexpr std::array<int, 7> kAptDatVersions = {850, 1000, 1050, 1100, 1130, 1200, 1210};

// Reads a file's airports one after another. Rows of codes it does not know are skipped and
// counted; a known row that is malformed is an AptDatError.
class AptDatReader {
 public:
  // Opens the file (gzip or plain) and reads its two header lines.
  explicit AptDatReader(const std::string& path);
  // The same over text in memory (tests, fuzzing); `source` names it in messages.
  AptDatReader(std::string_view text, std::string source);
  ~AptDatReader();
  AptDatReader(const AptDatReader&) = delete;
  AptDatReader& operator=(const AptDatReader&) = delete;

  [[nodiscard]] int version() const { return version_; }
  // The next airport with every row read; false at the file's end (its 99 row).
  bool next(AptAirport& out);
  // The next airport whose ICAO code is `icao`, skipping others' rows unread; false at the end.
  bool find(std::string_view icao, AptAirport& out);
  // The next airport whose reference point lies within `radius_m` of `centre` (geodesic); the
  // others' rows after their datum and runways are skipped unread. False at the end.
  bool next_within(LatLon centre, double radius_m, AptAirport& out);

  struct Near {
    LatLon centre;
    double radius_m = 0.0;
  };
  [[nodiscard]] std::uint64_t bytes_read() const { return bytes_; }
  [[nodiscard]] std::size_t skipped_rows() const { return skipped_; }

 private:
  struct Source;
  void read_header();
  bool next_line(std::string_view& line);
  bool read_airport_header(std::string_view line, AptAirport& out);
  // Reads the airport's rows; false (the rest skipped) when `near` is given and it lies outside.
  bool read_airport_rows(AptAirport& out, const Near* near = nullptr);
  bool next_impl(AptAirport& out, const Near* near);
  void skip_airport();
  [[noreturn]] void fail(const std::string& what) const;
  void fill();

  std::unique_ptr<Source> source_;
  std::string name_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  // unread bytes in buffer_
  bool eof_ = false, ended_ = false;
  std::optional<std::string> pending_;  // an airport header read ahead
  std::size_t pending_line_ = 0;
  std::size_t line_ = 0;
  std::uint64_t bytes_ = 0;
  std::size_t skipped_ = 0;
  int version_ = 0;
};

// The airport `icao` of a file; AptDatError naming the file when it holds none.
AptAirport find_airport(const std::string& path, std::string_view icao);
// Every airport whose reference point lies within `radius_m` of `centre` (geodesic distance).
std::vector<AptAirport> airports_within(const std::string& path, LatLon centre, double radius_m);

}  // namespace caligo::airports
