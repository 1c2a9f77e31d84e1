#include "caligo/airports/apt_dat.hpp"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "caligo/geodesy/geodesy.hpp"

namespace caligo::airports {
namespace {

constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
constexpr std::size_t kLongestLine = std::size_t{64} << 10;  // a row longer is refused

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

// A field as messages quote it: at most 40 characters.
std::string shown(std::string_view field) {
  return field.size() <= 40 ? std::string(field) : std::string(field.substr(0, 40)) + "...";
}

// A row split at blanks; `rest(k)` is the text from field k on (names that hold spaces).
struct Row {
  std::string_view text;
  std::vector<std::string_view> fields;
  explicit Row(std::string_view line) : text(line) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (i > start) fields.push_back(line.substr(start, i - start));
    }
  }
  [[nodiscard]] std::string rest(std::size_t k) const {
    if (k >= fields.size()) return {};
    const std::size_t from = static_cast<std::size_t>(fields[k].data() - text.data());
    std::string_view r = text.substr(from);
    while (!r.empty() && is_space(r.back())) r.remove_suffix(1);
    return std::string(r);
  }
};

// The leading row code of a line, or -1 (blank line, or no number first).
int row_code(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && is_space(line[i])) ++i;
  int code = 0, digits = 0;
  while (i < line.size() && line[i] >= '0' && line[i] <= '9' && digits < 6) {
    code = code * 10 + (line[i] - '0');
    ++i, ++digits;
  }
  if (digits == 0 || (i < line.size() && !is_space(line[i]))) return -1;
  return code;
}

}  // namespace

// --- The byte source: zlib reads gzip and passes plain files through ---------------------------

struct AptDatReader::Source {
  gzFile file = nullptr;
  std::string_view memory;
  std::size_t memory_at = 0;
  ~Source() {
    if (file != nullptr) gzclose(file);
  }
};

AptDatReader::AptDatReader(const std::string& path)
    : source_(std::make_unique<Source>()), name_(path) {
  source_->file = gzopen(path.c_str(), "rb");
  if (source_->file == nullptr) {
    throw AptDatError(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  gzbuffer(source_->file, 256 * 1024);
  read_header();
}

AptDatReader::AptDatReader(std::string_view text, std::string source)
    : source_(std::make_unique<Source>()), name_(std::move(source)) {
  source_->memory = text;
  read_header();
}

void AptDatReader::read_header() {
  // A file is read a buffer at a time; text in memory is copied in whole (no larger than it).
  buffer_.resize(source_->file != nullptr ? kBufferBytes + kLongestLine
                                          : source_->memory.size() + 1);
  std::string_view line;
  // Line 1: "I" (or "A"), the line-ending convention's mark; line 2: the version and copyright.
  if (!next_line(line)) fail("empty file: not an apt.dat");
  const Row mark(line);
  if (mark.fields.empty() || (mark.fields[0] != "I" && mark.fields[0] != "A")) {
    fail("the first line must be 'I' or 'A' (an apt.dat's header)");
  }
  if (!next_line(line)) fail("the file ends after its first line: no version line");
  const Row v(line);
  int version = 0;
  if (v.fields.empty() ||
      std::from_chars(v.fields[0].data(), v.fields[0].data() + v.fields[0].size(), version).ec !=
          std::errc()) {
    fail("the second line must begin with the file's version number");
  }
  if (std::find(kAptDatVersions.begin(), kAptDatVersions.end(), version) == kAptDatVersions.end()) {
    fail("version " + std::to_string(version) +
         " is not read (850, 1000, 1050, 1100, 1130, 1200 and 1210 are)");
  }
  version_ = version;
}

AptDatReader::~AptDatReader() = default;

void AptDatReader::fail(const std::string& what) const {
  throw AptDatError(name_ + ":" + std::to_string(line_) + ": " + what);
}

void AptDatReader::fill() {
  // Keep the unread tail, then read after it.
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t room = buffer_.size() - end_;
  std::size_t got = 0;
  if (source_->file != nullptr) {
    const int n = gzread(source_->file, buffer_.data() + end_, static_cast<unsigned>(room));
    if (n < 0) {
      int code = 0;
      const char* what = gzerror(source_->file, &code);
      fail(std::string("reading: ") + (what != nullptr ? what : "zlib error"));
    }
    got = static_cast<std::size_t>(n);
    if (got == 0) {
      int code = 0;
      gzerror(source_->file, &code);
      if (code == Z_BUF_ERROR) {
        ++line_;
        fail("the compressed data ends early (a truncated .gz file)");
      }
    }
  } else {
    got = std::min(room, source_->memory.size() - source_->memory_at);
    if (got > 0) {
      std::memcpy(buffer_.data() + end_, source_->memory.data() + source_->memory_at, got);
    }
    source_->memory_at += got;
  }
  if (got == 0) eof_ = true;
  end_ += got;
  bytes_ += got;
}

bool AptDatReader::next_line(std::string_view& line) {
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const auto* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (nl != nullptr) {
      line = std::string_view(start, static_cast<std::size_t>(nl - start));
      begin_ += line.size() + 1;
      ++line_;
      if (line.size() >= kLongestLine) fail("a row longer than 64 KiB: not an apt.dat");
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      return true;
    }
    if (eof_) {
      if (begin_ == end_) return false;
      line = std::string_view(start, end_ - begin_);  // a last line without its newline
      begin_ = end_;
      ++line_;
      if (line.size() >= kLongestLine) fail("a row longer than 64 KiB: not an apt.dat");
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      return true;
    }
    if (end_ - begin_ >= kLongestLine) {
      ++line_;
      fail("a row longer than 64 KiB: not an apt.dat");
    }
    fill();
  }
}

// --- Rows ---------------------------------------------------------------------------------------

namespace {

class RowReader {
 public:
  RowReader(const Row& row, int code, const std::string& source, std::size_t line)
      : row_(row), code_(code), source_(source), line_(line) {}

  void need(std::size_t count, std::string_view layout) const {
    if (row_.fields.size() < count) {
      fail("row " + std::to_string(code_) + " has " + std::to_string(row_.fields.size()) +
           " fields, needs " + std::to_string(count) + " (" + std::string(layout) + ")");
    }
  }
  [[nodiscard]] double number(std::size_t k, std::string_view what, double lo, double hi) const {
    const std::string_view f = row_.fields.at(k);
    double v = 0.0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v)) {
      fail("row " + std::to_string(code_) + ": " + std::string(what) + " '" + shown(f) +
           "' is not a number");
    }
    if (!(v >= lo && v <= hi)) {
      fail("row " + std::to_string(code_) + ": " + std::string(what) + " " + shown(f) +
           " lies outside " + trim(lo) + ".." + trim(hi));
    }
    return v;
  }
  [[nodiscard]] int integer(std::size_t k, std::string_view what, int lo, int hi) const {
    const std::string_view f = row_.fields.at(k);
    int v = 0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size()) {
      fail("row " + std::to_string(code_) + ": " + std::string(what) + " '" + shown(f) +
           "' is not a whole number");
    }
    if (v < lo || v > hi) {
      fail("row " + std::to_string(code_) + ": " + std::string(what) + " " + shown(f) +
           " lies outside " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    return v;
  }
  [[nodiscard]] LatLon position(std::size_t k, std::string_view what) const {
    return {number(k, std::string(what) + " latitude", -90, 90),
            number(k + 1, std::string(what) + " longitude", -180, 180)};
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw AptDatError(source_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  static std::string trim(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  const Row& row_;
  int code_;
  const std::string& source_;
  std::size_t line_;
};

bool is_airport_header(int code) {
  return code == 1 || code == 16 || code == 17;
}
bool is_feature_header(int code) {
  return code == 110 || code == 120 || code == 130;
}
bool is_node(int code) {
  return code >= 111 && code <= 116;
}

}  // namespace

bool AptDatReader::read_airport_header(std::string_view line, AptAirport& out) {
  const Row row(line);
  const int code = row_code(line);
  const RowReader in(row, code, name_, line_);
  in.need(5, "code, elevation ft, 2 unused, ICAO code, name");
  out = AptAirport{};
  out.row_code = code;
  out.elevation_ft = in.number(1, "elevation (ft)", -2000, 30000);
  out.icao = std::string(row.fields[4]);
  out.name = row.rest(5);
  out.line = line_;
  return true;
}

namespace {
// Whether the airport's reference point lies within the radius, `margin_m` beyond it allowed.
bool within(const AptAirport& a, const AptDatReader::Near& near, double margin_m = 0.0) {
  const std::optional<LatLon> ref = a.reference();
  if (!ref) return false;
  const double radius = near.radius_m + margin_m;
  // A cheap bound first: a degree of latitude is at least 110.5 km.
  if (std::fabs(ref->lat_deg - near.centre.lat_deg) * 110.5e3 > radius) return false;
  return geodesy::geodesic_inverse(near.centre.lat_deg, near.centre.lon_deg, ref->lat_deg,
                                   ref->lon_deg)
             .length_m <= radius;
}
// How far an airport's reference point may still move once its first runways are read (later
// runway rows move their mean by less than the airport's size); the datum never moves.
constexpr double kReferenceMarginM = 50e3;
}  // namespace

void AptDatReader::skip_airport() {
  std::string_view line;
  while (next_line(line)) {
    if (line.empty() || (line[0] != '1' && line[0] != '9' && !is_space(line[0]))) continue;
    const int code = row_code(line);
    if (code == 99) {
      ended_ = true;
      return;
    }
    if (is_airport_header(code)) {
      pending_ = std::string(line);
      pending_line_ = line_;
      return;
    }
  }
}

namespace {

// Row 100: a land runway, its width, surface and lights, and each end.
AptRunway read_runway_row(const RowReader& in, const Row& row) {
  in.need(26,
          "width, surface, shoulder, smoothness, centreline lights, edge lights, "
          "distance signs, then per end: designator, lat, lon, displaced threshold, "
          "blast pad, markings, approach lights, TDZ lights, REIL");
  AptRunway r;
  r.width_m = in.number(1, "width (m)", 1, 300);
  r.surface = in.integer(2, "surface", 0, 99);
  r.shoulder = in.integer(3, "shoulder", 0, 99);
  r.smoothness = in.number(4, "smoothness", 0, 1);
  r.centreline_lights = in.integer(5, "centreline lights", 0, 1) == 1;
  r.edge_lights = in.integer(6, "edge lights", 0, 3);
  r.distance_signs = in.integer(7, "distance signs", 0, 1) == 1;
  for (std::size_t e = 0; e < 2; ++e) {
    const std::size_t k = 8 + 9 * e;
    const std::string end = "end " + std::to_string(e + 1);
    AptRunwayEnd& x = r.ends[e];
    x.designator = std::string(row.fields[k]);
    if (x.designator.size() > 8) in.fail("row 100: " + end + "'s designator is too long");
    x.position = in.position(k + 1, end);
    x.displaced_threshold_m = in.number(k + 3, end + " displaced threshold (m)", 0, 5000);
    x.blast_pad_m = in.number(k + 4, end + " blast pad (m)", 0, 5000);
    x.markings = in.integer(k + 5, end + " markings", 0, 99);
    x.approach_lighting = in.integer(k + 6, end + " approach lighting", 0, 12);
    x.touchdown_zone_lights = in.integer(k + 7, end + " TDZ lights", 0, 1) == 1;
    x.reil = in.integer(k + 8, end + " REIL", 0, 2);
  }
  return r;
}

// Row 21: a lighting object (VASI, PAPI, runway guard) and the runway it serves.
AptLightingObject read_lighting_object_row(const RowReader& in, const Row& row) {
  in.need(7, "lat, lon, type, orientation, glide path, runway[, description]");
  AptLightingObject o;
  o.position = in.position(1, "position");
  o.type = in.integer(3, "type", 1, 99);
  o.orientation_deg = in.number(4, "orientation (deg)", -360, 360);
  o.glide_path_deg = in.number(5, "glide path (deg)", 0, 90);
  o.runway = std::string(row.fields[6]);
  o.description = row.rest(7);
  return o;
}

// Row 18: a beacon.
AptBeacon read_beacon_row(const RowReader& in, const Row& row) {
  in.need(4, "lat, lon, type[, name]");
  AptBeacon b;
  b.position = in.position(1, "position");
  b.type = in.integer(3, "type", 0, 4);
  b.name = row.rest(4);
  return b;
}

// Rows 111..116: a node of a pavement, line or boundary (112, 114, 116 with a control point).
AptNode read_node_row(const RowReader& in, const Row& row, int code) {
  const bool bezier = code == 112 || code == 114 || code == 116;
  const std::size_t first_attribute = bezier ? 5 : 3;
  in.need(first_attribute, bezier ? "lat, lon, control lat, control lon[, line, lighting]"
                                  : "lat, lon[, line, lighting]");
  AptNode n;
  n.position = in.position(1, "node");
  if (bezier) n.control = in.position(3, "control point");
  for (std::size_t k = first_attribute; k < row.fields.size() && k < first_attribute + 2; ++k) {
    const int attribute = in.integer(k, "line or lighting type", 0, 999);
    if (attribute >= 100)
      n.lighting = attribute;
    else
      n.line_type = attribute;
  }
  return n;
}

// Row 1302: metadata, `1302 key value`; the datum gives the reference point.
void read_metadata_row(const RowReader& in, const Row& row, AptAirport& out) {
  if (row.fields.size() >= 3 && (row.fields[1] == "datum_lat" || row.fields[1] == "datum_lon")) {
    const bool lat = row.fields[1] == "datum_lat";
    const double v = in.number(2, row.fields[1], lat ? -90 : -180, lat ? 90 : 180);
    if (!out.datum) out.datum = LatLon{};
    (lat ? out.datum->lat_deg : out.datum->lon_deg) = v;
  }
}

}  // namespace

bool AptDatReader::read_airport_rows(AptAirport& out, const Near* near) {
  std::string_view line;
  AptFeature* feature = nullptr;
  bool chain_open = false;
  // With `near`, an airport is placed once its datum or first runways are read (files list them
  // before pavements, lines and the rest): one too far is skipped from its first row of those,
  // the rest unread. One that may still be near is read to its end and decided exactly.
  bool checked = near == nullptr;
  while (next_line(line)) {
    const int code = row_code(line);
    if (code < 0) {
      const Row blank(line);
      if (blank.fields.empty()) continue;  // blank lines are allowed
      fail("a row must begin with its row code, a whole number: '" + shown(blank.fields[0]) + "'");
    }
    if (!checked && (code >= 110 || is_airport_header(code) || code == 99) && code != 1302 &&
        out.reference()) {
      if (!within(out, *near, out.datum ? 0.0 : kReferenceMarginM)) {
        if (is_airport_header(code)) {
          pending_ = std::string(line);
          pending_line_ = line_;
        } else if (code == 99) {
          ended_ = true;
        } else {
          skip_airport();
        }
        return false;
      }
      checked = true;
    }
    if (is_airport_header(code)) {
      pending_ = std::string(line);
      pending_line_ = line_;
      break;
    }
    if (code == 99) {
      ended_ = true;
      break;
    }
    const Row row(line);
    const RowReader in(row, code, name_, line_);
    if (code == 100) {
      out.runways.push_back(read_runway_row(in, row));
      out.runways.back().line = line_;
    } else if (code == 101) {
      ++out.water_runways;
    } else if (code == 102) {
      in.need(4, "designator, lat, lon, ...");
      out.helipads.push_back(in.position(2, "helipad"));
    } else if (code == 21) {
      out.lighting_objects.push_back(read_lighting_object_row(in, row));
      out.lighting_objects.back().line = line_;
    } else if (code == 18) {
      out.beacons.push_back(read_beacon_row(in, row));
      out.beacons.back().line = line_;
    } else if (is_feature_header(code)) {
      AptFeature f;
      f.row_code = code;
      f.name = row.rest(code == 110 ? 4 : 1);
      f.line = line_;
      out.features.push_back(std::move(f));
      feature = &out.features.back();
      chain_open = false;
    } else if (is_node(code)) {
      if (feature == nullptr) {
        fail("row " + std::to_string(code) +
             ": a node outside a pavement (110), line (120) or "
             "boundary (130)");
      }
      const AptNode n = read_node_row(in, row, code);
      if (!chain_open) {
        feature->chains.emplace_back();
        chain_open = true;
      }
      feature->chains.back().nodes.push_back(n);
      if (code >= 113) {  // 113/114 close the chain, 115/116 end it
        feature->chains.back().closed = code <= 114;
        chain_open = false;
      }
    } else if (code == 1302) {
      read_metadata_row(in, row, out);
    } else {
      ++skipped_;
    }
    // A row of another kind between a feature's nodes ends the feature.
    if (!is_feature_header(code) && !is_node(code)) feature = nullptr, chain_open = false;
  }
  return near == nullptr || within(out, *near);
}

bool AptDatReader::next_impl(AptAirport& out, const Near* near) {
  for (;;) {  // airports that lie too far are skipped, one after another
    std::string_view line;
    if (pending_) {
      const std::string header = std::move(*pending_);
      pending_.reset();
      const std::size_t here = line_;
      line_ = pending_line_;
      read_airport_header(header, out);
      line_ = here;
    } else {
      for (;;) {
        if (ended_ || !next_line(line)) {
          if (!ended_) fail("the file ends without its closing 99 row (truncated?)");
          return false;
        }
        const int code = row_code(line);
        if (code == 99) {
          ended_ = true;
          return false;
        }
        if (is_airport_header(code)) {
          read_airport_header(line, out);
          break;
        }
        const Row row(line);
        if (row.fields.empty()) continue;
        if (code < 0) fail("a row must begin with its row code: '" + shown(row.fields[0]) + "'");
        ++skipped_;  // rows before the first airport
      }
    }
    const bool wanted = read_airport_rows(out, near);
    if (!ended_ && !pending_) fail("the file ends without its closing 99 row (truncated?)");
    if (wanted) return true;
  }
}

bool AptDatReader::next(AptAirport& out) {
  return next_impl(out, nullptr);
}

bool AptDatReader::next_within(LatLon centre, double radius_m, AptAirport& out) {
  const Near near{centre, radius_m};
  return next_impl(out, &near);
}

bool AptDatReader::find(std::string_view icao, AptAirport& out) {
  std::string_view line;
  if (pending_) {
    const Row row(*pending_);
    if (row.fields.size() >= 5 && row.fields[4] == icao) return next(out);
    pending_.reset();
  }
  while (!ended_ && next_line(line)) {
    // Only airport headers (1, 16, 17: the ICAO code is the 5th field) and the end (99) are
    // looked at; rows begin with their code, blanks before it allowed.
    if (line.empty() || (line[0] != '1' && line[0] != '9' && !is_space(line[0]))) continue;
    const int code = row_code(line);
    if (code == 99) {
      ended_ = true;
      break;
    }
    if (!is_airport_header(code)) continue;
    const Row row(line);
    if (row.fields.size() >= 5 && row.fields[4] == icao) {
      read_airport_header(line, out);
      read_airport_rows(out);
      if (!ended_ && !pending_) fail("the file ends without its closing 99 row (truncated?)");
      return true;
    }
  }
  if (!ended_) fail("the file ends without its closing 99 row (truncated?)");
  return false;
}

std::optional<LatLon> AptAirport::reference() const {
  if (datum) return datum;
  if (runways.empty()) {
    if (helipads.empty()) return std::nullopt;
    double lat = 0.0, lon = 0.0;
    for (const LatLon& h : helipads) lat += h.lat_deg, lon += h.lon_deg;
    const auto n = static_cast<double>(helipads.size());
    return LatLon{lat / n, lon / n};
  }
  double lat = 0.0, lon = 0.0;
  // Longitudes averaged about the first end's, so an airport on the antimeridian stays whole.
  const double lon0 = runways.front().ends[0].position.lon_deg;
  for (const AptRunway& r : runways) {
    for (const AptRunwayEnd& e : r.ends) {
      lat += e.position.lat_deg;
      double d = e.position.lon_deg - lon0;
      if (d > 180.0) d -= 360.0;
      if (d < -180.0) d += 360.0;
      lon += d;
    }
  }
  const double n = 2.0 * static_cast<double>(runways.size());
  double mean_lon = lon0 + lon / n;
  if (mean_lon > 180.0) mean_lon -= 360.0;
  if (mean_lon < -180.0) mean_lon += 360.0;
  return LatLon{lat / n, mean_lon};
}

AptAirport find_airport(const std::string& path, std::string_view icao) {
  AptDatReader reader(path);
  AptAirport a;
  if (!reader.find(icao, a)) {
    throw AptDatError(path + ": no airport '" + std::string(icao) + "' in the file");
  }
  return a;
}

std::vector<AptAirport> airports_within(const std::string& path, LatLon centre, double radius_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("the radius must be a finite distance > 0 m");
  }
  AptDatReader reader(path);
  std::vector<AptAirport> found;
  AptAirport a;
  while (reader.next_within(centre, radius_m, a)) found.push_back(std::move(a));
  return found;
}

}  // namespace caligo::airports
