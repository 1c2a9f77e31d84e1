// The apt.dat reader against the fixtures (tests/data/apt/, written from the format
// specification by make_fixtures.py), and apt.dat airports as scenes.
#include "caligo/airports/apt_dat.hpp"

#include <zlib.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caligo/airports/airport_scene.hpp"
#include "caligo/geodesy/geodesy.hpp"

namespace caligo::airports {
namespace {

const std::string kData = CALIGO_TEST_DATA_DIR "/apt";

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<AptAirport> read_all(AptDatReader& reader) {
  std::vector<AptAirport> out;
  AptAirport a;
  while (reader.next(a)) out.push_back(a);
  return out;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("caligo_apt_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(AptDat, ReadsTheFixturesRowsFieldByField) {
  AptDatReader reader(kData + "/fixture_1000.dat");
  EXPECT_EQ(reader.version(), 1000);
  const std::vector<AptAirport> all = read_all(reader);
  ASSERT_EQ(all.size(), 3U);
  const AptAirport& a = all[0];
  EXPECT_EQ(a.row_code, 1);
  EXPECT_EQ(a.icao, "XKLA");
  EXPECT_EQ(a.name, "Caligo Intl");
  EXPECT_DOUBLE_EQ(a.elevation_ft, 1420.0);
  EXPECT_EQ(a.line, 4U);
  ASSERT_EQ(a.runways.size(), 2U);
  // 100 60.00 2 0 0.25 1 3 1 16 46.91550343 7.49099609 0.00 60.00 3 2 1 0 34 ... 0.00 0.00 3 8 0 2
  const AptRunway& r = a.runways[0];
  EXPECT_DOUBLE_EQ(r.width_m, 60.0);
  EXPECT_EQ(r.surface, 2);
  EXPECT_TRUE(r.centreline_lights);
  EXPECT_EQ(r.edge_lights, 3);
  EXPECT_EQ(r.ends[0].designator, "16");
  EXPECT_DOUBLE_EQ(r.ends[0].position.lat_deg, 46.91550343);
  EXPECT_DOUBLE_EQ(r.ends[0].position.lon_deg, 7.49099609);
  EXPECT_DOUBLE_EQ(r.ends[0].blast_pad_m, 60.0);
  EXPECT_EQ(r.ends[0].markings, 3);
  EXPECT_EQ(r.ends[0].approach_lighting, 2);
  EXPECT_TRUE(r.ends[0].touchdown_zone_lights);
  EXPECT_EQ(r.ends[1].designator, "34");
  EXPECT_EQ(r.ends[1].approach_lighting, 8);
  EXPECT_EQ(r.ends[1].reil, 2);
  EXPECT_DOUBLE_EQ(a.runways[1].ends[1].displaced_threshold_m, 300.0);
  ASSERT_EQ(a.lighting_objects.size(), 6U);
  EXPECT_EQ(a.lighting_objects[0].type, 2);
  EXPECT_DOUBLE_EQ(a.lighting_objects[0].orientation_deg, 158.3);
  EXPECT_DOUBLE_EQ(a.lighting_objects[0].glide_path_deg, 3.0);
  EXPECT_EQ(a.lighting_objects[0].runway, "16");
  EXPECT_EQ(a.lighting_objects[0].description, "PAPI-4L");
  EXPECT_EQ(a.lighting_objects[3].description, "Tri-colour VASI");
  ASSERT_EQ(a.beacons.size(), 1U);
  EXPECT_EQ(a.beacons[0].type, 1);
  // Three lines, a pavement and a boundary; the lines open, the others closed.
  ASSERT_EQ(a.features.size(), 5U);
  EXPECT_EQ(a.features[0].name, "Taxiway A centreline");
  ASSERT_EQ(a.features[0].chains.size(), 1U);
  ASSERT_EQ(a.features[0].chains[0].nodes.size(), 3U);
  EXPECT_EQ(a.features[0].chains[0].nodes[0].line_type, 1);
  EXPECT_EQ(a.features[0].chains[0].nodes[0].lighting, 101);
  EXPECT_EQ(a.features[0].chains[0].nodes[2].lighting, 0);
  EXPECT_FALSE(a.features[0].chains[0].closed);
  EXPECT_EQ(a.features[1].chains[0].nodes[0].lighting, 102);
  EXPECT_EQ(a.features[1].chains[0].nodes[0].line_type, 0);
  EXPECT_EQ(a.features[3].row_code, 110);
  EXPECT_EQ(a.features[3].name, "Apron");
  EXPECT_TRUE(a.features[3].chains[0].closed);
  EXPECT_EQ(all[1].icao, "XSML");
  EXPECT_EQ(all[2].row_code, 17);
  ASSERT_EQ(all[2].helipads.size(), 1U);
  EXPECT_DOUBLE_EQ(all[2].helipads[0].lat_deg, 47.0);
  // Skipped, by code: 14, 19, 15, 50, 54 (XKLA).
  EXPECT_EQ(reader.skipped_rows(), 5U);
  EXPECT_EQ(reader.bytes_read(), std::filesystem::file_size(kData + "/fixture_1000.dat"));
}

TEST(AptDat, Version1200WithCrLfAndItsMetadata) {
  AptDatReader reader(kData + "/fixture_1200.dat");
  EXPECT_EQ(reader.version(), 1200);
  const std::vector<AptAirport> all = read_all(reader);
  ASSERT_EQ(all.size(), 2U);
  ASSERT_TRUE(all[0].datum.has_value());
  EXPECT_DOUBLE_EQ(all[0].datum->lat_deg, 51.2);
  EXPECT_DOUBLE_EQ(all[0].datum->lon_deg, -1.3);
  EXPECT_DOUBLE_EQ(all[0].reference()->lat_deg, 51.2);
  EXPECT_EQ(all[0].name, "Calvert Field");  // no CR kept
  ASSERT_EQ(all[0].runways.size(), 3U);
  EXPECT_EQ(all[0].runways[0].surface, 20);
  EXPECT_EQ(all[0].runways[2].ends[1].designator, "20");
  EXPECT_EQ(all[0].runways[2].ends[1].reil, 1);
  EXPECT_EQ(all[1].row_code, 16);
  EXPECT_EQ(all[1].water_runways, 1U);
  ASSERT_EQ(all[1].features.size(), 1U);
  ASSERT_TRUE(all[1].features[0].chains[0].nodes[0].control.has_value());
  EXPECT_DOUBLE_EQ(all[1].features[0].chains[0].nodes[0].control->lon_deg, -1.397);
  // 1300, 1201, 1202, 1050 and the 1302s that are not the datum.
  EXPECT_EQ(reader.skipped_rows(), 4U);
}

TEST(AptDat, ReferencePointIsTheMeanOfTheRunwayEnds) {
  const AptAirport a = find_airport(kData + "/fixture_1000.dat", "XSML");
  ASSERT_TRUE(a.reference().has_value());
  const auto& e = a.runways[0].ends;
  EXPECT_DOUBLE_EQ(a.reference()->lat_deg, (e[0].position.lat_deg + e[1].position.lat_deg) / 2);
  EXPECT_NEAR(a.reference()->lon_deg, (e[0].position.lon_deg + e[1].position.lon_deg) / 2, 1e-12);
  // A heliport is placed by its helipads.
  const AptAirport heliport = find_airport(kData + "/fixture_1000.dat", "XHEL");
  ASSERT_TRUE(heliport.reference().has_value());
  EXPECT_DOUBLE_EQ(heliport.reference()->lon_deg, 7.7);
  AptAirport nowhere;
  EXPECT_FALSE(nowhere.reference().has_value());
}

TEST(AptDat, FindSkipsToTheAirportAndReadsItAsNextDoes) {
  AptDatReader all(kData + "/fixture_1000.dat");
  const std::vector<AptAirport> airports = read_all(all);
  AptDatReader reader(kData + "/fixture_1000.dat");
  AptAirport found;
  ASSERT_TRUE(reader.find("XSML", found));
  EXPECT_EQ(found.line, airports[1].line);
  EXPECT_EQ(found.runways.size(), 1U);
  EXPECT_DOUBLE_EQ(found.runways[0].ends[1].position.lon_deg,
                   airports[1].runways[0].ends[1].position.lon_deg);
  AptAirport next;
  ASSERT_TRUE(reader.find("XHEL", next));  // the header it stopped on is not lost
  EXPECT_EQ(next.icao, "XHEL");
  EXPECT_FALSE(reader.find("XKLA", next));  // behind it now
  EXPECT_THROW(find_airport(kData + "/fixture_1000.dat", "XNONE"), AptDatError);
}

void write_gzip(const std::string& path, const std::string& data) {
  gzFile g = gzopen(path.c_str(), "wb9");
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(gzwrite(g, data.data(), static_cast<unsigned>(data.size())),
            static_cast<int>(data.size()));
  gzclose(g);
}

TEST(AptDat, GzipReadsAsThePlainFile) {
  const std::string plain = kData + "/fixture_1000.dat";
  const std::string gz = temp_path("fixture.dat.gz");
  write_gzip(gz, slurp(plain));
  ASSERT_LT(std::filesystem::file_size(gz), std::filesystem::file_size(plain));
  AptDatReader a(plain), b(gz);
  const std::vector<AptAirport> x = read_all(a), y = read_all(b);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].icao, y[i].icao);
    ASSERT_EQ(x[i].runways.size(), y[i].runways.size());
    for (std::size_t k = 0; k < x[i].runways.size(); ++k) {
      EXPECT_EQ(std::memcmp(&x[i].runways[k].ends[1].position, &y[i].runways[k].ends[1].position,
                            sizeof(LatLon)),
                0);
    }
  }
  EXPECT_EQ(a.bytes_read(), b.bytes_read());
  // The same scene through --scene's path: the .gz is named directly.
  const Scene s1 = load_apt_scene(*parse_apt_scene_name(plain + ":XKLA"));
  const Scene s2 = load_apt_scene(*parse_apt_scene_name(gz + ":XKLA"));
  ASSERT_EQ(s1.lights.size(), s2.lights.size());
  EXPECT_EQ(std::memcmp(&s1.lights.back().east_m, &s2.lights.back().east_m, sizeof(double)), 0);
  std::filesystem::remove(gz);
}

TEST(AptDat, TruncatedGzipIsNamedAsSuch) {
  const std::string text = slurp(kData + "/fixture_1000.dat");
  const std::string gz = temp_path("cut.dat.gz");
  write_gzip(gz, text);
  std::filesystem::resize_file(gz, std::filesystem::file_size(gz) / 2);
  try {
    AptDatReader reader(gz);
    read_all(reader);
    FAIL() << "a truncated .gz read to its end";
  } catch (const AptDatError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(gz + ":", 0), 0U) << e.what();
  }
  std::filesystem::remove(gz);
}

TEST(AptDat, MalformedRowsNameTheFileLineAndField) {
  const std::string head = "I\n1000 Version\n\n1 100 0 0 XBAD Bad\n";
  const std::string runway =
      "100 30.00 1 0 0.25 0 2 1 09 47.10000000 7.90000000 0 0 1 0 0 0 27 47.10000000 7.91000000 "
      "0 0 1 0 0 0\n";
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"", "t.dat:0: empty file"},
      {"X\n1000\n99\n", "t.dat:1: the first line must be 'I' or 'A'"},
      {"I\n810 Version\n99\n", "t.dat:2: version 810 is not read"},
      {"I\nVersion\n99\n", "t.dat:2: the second line must begin with the file's version number"},
      {head + "100 30.00 1 0 0.25 0 2 1 09 47.1\n99\n", "t.dat:5: row 100 has 10 fields, needs 26"},
      {head + "100 30.00 1 0 0.25 0 2 1 09 97.1 7.9 0 0 1 0 0 0 27 47.1 7.91 0 0 1 0 0 0\n99\n",
       "t.dat:5: row 100: end 1 latitude 97.1 lies outside -90..90"},
      {head + "100 30.00 1 0 0.25 0 2 1 09 47.1 7.9 0 0 1 13 0 0 27 47.1 7.91 0 0 1 0 0 0\n99\n",
       "t.dat:5: row 100: end 1 approach lighting 13 lies outside 0..12"},
      {head + runway + "111 47.1 7.9\n99\n", "t.dat:6: row 111: a node outside a pavement"},
      {head + runway + "120 line\n112 47.1 7.9 47.2\n99\n",
       "t.dat:7: row 112 has 4 fields, needs 5"},
      {head + runway + "21 47.1 7.9 two 90 3 09\n99\n",
       "t.dat:6: row 21: type 'two' is not a whole number"},
      {head + runway + "18 47.1 7.9 7\n99\n", "t.dat:6: row 18: type 7 lies outside 0..4"},
      {head + runway + "abc 1 2\n99\n", "t.dat:6: a row must begin with its row code"},
      {head + runway, "t.dat:5: the file ends without its closing 99 row"},
      {head + runway + "1 nan 0 0 XTWO Two\n99\n",
       "t.dat:6: row 1: elevation (ft) 'nan' is not a number"},
      {"I\n1000\n" + std::string(70000, '7') + "\n99\n", "t.dat:3: a row longer than 64 KiB"},
  };
  for (const Case& c : cases) {
    try {
      AptDatReader reader(std::string_view(c.text), "t.dat");
      read_all(reader);
      ADD_FAILURE() << "accepted: " << c.text.substr(0, 80);
    } catch (const AptDatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.message, 0), 0U) << e.what();
      EXPECT_LT(std::string(e.what()).size(), 400U);  // a message quotes fields, not files
    }
  }
}

TEST(AptDat, UnknownRowsAreSkippedAndCounted) {
  AptDatReader reader(std::string_view("I\n1200 x\n\n1 10 0 0 XU U\n1400 a b c\n1500 z\n"
                                       "100 30.00 1 0 0.25 0 2 1 09 47.1 7.9 0 0 1 0 0 0 27 47.1 "
                                       "7.91 0 0 1 0 0 0\n99\n"),
                      "u.dat");
  const std::vector<AptAirport> all = read_all(reader);
  ASSERT_EQ(all.size(), 1U);
  EXPECT_EQ(all[0].runways.size(), 1U);
  EXPECT_EQ(reader.skipped_rows(), 2U);
}

// --- As scenes ----------------------------------------------------------------------------------

TEST(AirportScene, LightsStandOnTheEllipsoidsGround) {
  const AptAirport a = find_airport(kData + "/fixture_1000.dat", "XKLA");
  const Scene s = airport_scene(a);
  const geodesy::SceneFrame frame(s.origin);
  const double ground = a.elevation_ft * 0.3048;
  for (const LightPoint& l : s.lights) {
    if (l.kind != LightKind::edge) continue;
    // The edge lights stand 0.35 m above the ground, which falls away from the origin by d²/2R
    // (R the Earth's radius of curvature there, 6.37e6 m within 0.5 %): 0.45 m at 2.4 km.
    EXPECT_NEAR(frame.to_geodetic(l.east_m, l.north_m, l.up_m).height_m - ground, 0.35, 1e-6);
    const double d = std::hypot(l.east_m, l.north_m);
    EXPECT_NEAR(l.up_m, 0.35 - d * d / (2 * 6.37e6), 0.005 * d * d / (2 * 6.37e6) + 1e-3);
  }
  for (const RunwayEnd& e : s.runway_ends) {
    EXPECT_NEAR(frame.to_geodetic(e.threshold_east_m, e.threshold_north_m, e.elevation_m).height_m,
                ground, 1e-6);
  }
}

TEST(AirportScene, DisplacedThresholdAndItsRedEdgeLights) {
  const AptAirport a = find_airport(kData + "/fixture_1000.dat", "XKLA");
  const Scene s = airport_scene(a);
  const geodesy::SceneFrame frame(s.origin);
  const RunwayEnd& e28 = s.runway_ends[*find_runway_end(s, "28")];
  EXPECT_DOUBLE_EQ(e28.displaced_threshold_m, 300.0);
  // The threshold lies 300 m from the runway's end given in the file.
  const auto end = frame.to_scene({a.runways[1].ends[1].position.lat_deg,
                                   a.runways[1].ends[1].position.lon_deg, a.elevation_ft * 0.3048});
  EXPECT_NEAR(std::hypot(e28.threshold_east_m - end[0], e28.threshold_north_m - end[1]), 300.0,
              0.02);
  // Before it, seen from 28's approach: red edge lights, at the spacing's multiples below 300 m
  // (2530 m in 43 intervals of 58.8 m: 0 to 294 m, 6 a side).
  int red = 0;
  for (const LightPoint& l : s.lights) {
    if (l.kind == LightKind::edge && s.definitions[l.definition].signal == SignalColour::red) ++red;
  }
  EXPECT_EQ(red, 12);
}

TEST(AirportScene, TheInUseRunwayComesFirstWithItsReciprocal) {
  const AptAirport a = find_airport(kData + "/fixture_1000.dat", "XKLA");
  const Scene plain = airport_scene(a), in_use = airport_scene(a, "28");
  ASSERT_EQ(in_use.runway_ends.size(), 4U);
  EXPECT_EQ(in_use.runway_ends[0].designator, "28");
  EXPECT_EQ(in_use.runway_ends[1].designator, "10");
  EXPECT_EQ(in_use.runway_ends[2].designator, "16");
  EXPECT_EQ(in_use.runway_ends[3].designator, "34");
  EXPECT_EQ(plain.runway_ends[0].designator, "16");
  ASSERT_EQ(plain.lights.size(), in_use.lights.size());
  EXPECT_THROW(airport_scene(a, "99"), std::invalid_argument);
}

TEST(AirportScene, CurvedLineLightsLieOnTheirBezier) {
  const AptAirport a = find_airport(kData + "/fixture_1200.dat", "XBEZ");
  const Scene s = airport_scene(a);
  const geodesy::SceneFrame frame(s.origin);
  const double h = a.elevation_ft * 0.3048;
  const AptChain& c = a.features[0].chains[0];
  const auto at = [&](const LatLon& p) { return frame.to_scene({p.lat_deg, p.lon_deg, h}); };
  // The cubic: P0, its control, the next node's control mirrored about it, P3.
  const auto p0 = at(c.nodes[0].position), p1 = at(*c.nodes[0].control);
  const auto p3 = at(c.nodes[1].position), q = at(*c.nodes[1].control);
  const std::array<double, 3> p2{2 * p3[0] - q[0], 2 * p3[1] - q[1], 2 * p3[2] - q[2]};
  std::vector<std::array<double, 2>> curve;
  double length = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double t = i / 20000.0, u = 1 - t;
    std::array<double, 2> b{};
    for (int k = 0; k < 2; ++k) {
      b[static_cast<std::size_t>(k)] =
          u * u * u * p0[k] + 3 * u * u * t * p1[k] + 3 * u * t * t * p2[k] + t * t * t * p3[k];
    }
    if (!curve.empty()) length += std::hypot(b[0] - curve.back()[0], b[1] - curve.back()[1]);
    curve.push_back(b);
  }
  int on_line = 0;
  for (const LightPoint& l : s.lights) {
    if (l.kind != LightKind::taxiway_centreline) continue;
    double nearest = 1e9;
    for (const auto& b : curve)
      nearest = std::min(nearest, std::hypot(l.east_m - b[0], l.north_m - b[1]));
    EXPECT_LT(nearest, 0.25) << "light " << l.id;  // 16 chords a segment: within a few cm
    ++on_line;
  }
  // Both ways, every 30 m along the curve from its start.
  EXPECT_EQ(on_line, 2 * (static_cast<int>(std::floor(length / 30.0)) + 1));
}

TEST(AirportScene, ImportedSceneFileIsTheSameSceneBitForBit) {
  for (const Scene& s :
       {airport_scene(find_airport(kData + "/fixture_1000.dat", "XKLA"), "34"),
        airport_scene(find_airport(kData + "/fixture_1200.dat", "XCVT")), default_scene()}) {
    const Scene back = parse_scene(write_scene_toml(s), "import.toml");
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(std::memcmp(&back.origin.latitude_deg, &s.origin.latitude_deg, sizeof(double)), 0);
    EXPECT_EQ(back.step_groups, s.step_groups);
    ASSERT_EQ(back.definitions.size(), s.definitions.size());
    for (std::size_t i = 0; i < s.definitions.size(); ++i) {
      const LightDefinition &x = s.definitions[i], &y = back.definitions[i];
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.intensity.value(), y.intensity.value());
      EXPECT_EQ(x.colour.x, y.colour.x);
      EXPECT_EQ(x.signal, y.signal);
      EXPECT_EQ(x.beam.half_vertical_deg, y.beam.half_vertical_deg);
      EXPECT_EQ(x.beam.elevation_setting_deg, y.beam.elevation_setting_deg);
      EXPECT_EQ(x.beam.omnidirectional, y.beam.omnidirectional);
      EXPECT_EQ(x.flash.has_value(), y.flash.has_value());
      if (x.flash) {
        EXPECT_EQ(x.flash->period_s, y.flash->period_s);
      }
      ASSERT_EQ(x.sector.has_value(), y.sector.has_value()) << x.name;
      if (x.sector) {
        EXPECT_EQ(x.sector->elevation_deg, y.sector->elevation_deg);
        EXPECT_EQ(x.sector->above, y.sector->above);
        EXPECT_EQ(x.sector->up_to_deg, y.sector->up_to_deg);
      }
      EXPECT_EQ(x.step_group, y.step_group);
      EXPECT_EQ(x.significance, y.significance);
    }
    ASSERT_EQ(back.lights.size(), s.lights.size());
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
      const LightPoint &x = s.lights[i], &y = back.lights[i];
      EXPECT_EQ(x.definition, y.definition);
      EXPECT_EQ(x.kind, y.kind);
      EXPECT_EQ(x.east_m, y.east_m);
      EXPECT_EQ(x.north_m, y.north_m);
      EXPECT_EQ(x.up_m, y.up_m);
      EXPECT_EQ(x.axis_azimuth_deg, y.axis_azimuth_deg);
      EXPECT_EQ(x.flash_phase_s, y.flash_phase_s);
    }
    ASSERT_EQ(back.runway_ends.size(), s.runway_ends.size());
    for (std::size_t i = 0; i < s.runway_ends.size(); ++i) {
      const RunwayEnd &x = s.runway_ends[i], &y = back.runway_ends[i];
      EXPECT_EQ(x.designator, y.designator);
      EXPECT_EQ(x.threshold_east_m, y.threshold_east_m);
      EXPECT_EQ(x.elevation_m, y.elevation_m);
      EXPECT_EQ(x.heading_deg, y.heading_deg);
      EXPECT_EQ(x.length.value(), y.length.value());
      EXPECT_EQ(x.displaced_threshold_m, y.displaced_threshold_m);
      EXPECT_EQ(x.edge_definition, y.edge_definition);
    }
  }
}

TEST(AirportScene, APointFarFromItsAirportIsRefused) {
  // A beacon a degree north of its airport: a mistyped coordinate, not 111 km of taxiway lights.
  AptDatReader reader(std::string_view("I\n1000 v\n1 10 0 0 XFAR Far\n100 30.00 1 0 0.25 0 2 1 09 "
                                       "47.0 7.0 0 0 1 0 0 0 27 47.0 7.01 0 0 1 0 0 0\n18 48.0 7.0 "
                                       "1 BCN\n99\n"),
                      "far.dat");
  AptAirport a;
  ASSERT_TRUE(reader.next(a));
  try {
    (void)airport_scene(a);
    FAIL() << "laid out";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("airport XFAR (line 5): a point 111."), std::string::npos)
        << e.what();
  }
}

TEST(AirportsWithin, TheRadiusSelectsByGeodesicDistance) {
  const LatLon centre{46.95, 7.6};
  std::vector<std::string> icao;
  for (const AptAirport& a : airports_within(kData + "/fixture_1000.dat", centre, 60e3)) {
    icao.push_back(a.icao);
  }
  EXPECT_EQ(icao, (std::vector<std::string>{"XKLA", "XSML", "XHEL"}));
  // XSML's reference point lies 28 km away, XKLA's 8.4 km, XHEL's 9.1 km.
  EXPECT_EQ(airports_within(kData + "/fixture_1000.dat", centre, 20e3).size(), 2U);
  EXPECT_EQ(airports_within(kData + "/fixture_1000.dat", centre, 8.8e3).size(), 1U);
  const Scene s =
      load_apt_scene(*parse_apt_scene_name(kData + "/fixture_1000.dat:*"), centre, 60e3);
  EXPECT_EQ(s.lights.size(), 1691U + 127U + 3U);  // the heliport's beacon: 3 colours
  EXPECT_TRUE(find_runway_end(s, "XSML/27").has_value());
  EXPECT_DOUBLE_EQ(s.origin.latitude_deg, 46.95);
}

TEST(AptSceneName, PathIcaoAndRunway) {
  EXPECT_FALSE(parse_apt_scene_name("scene.toml").has_value());
  EXPECT_FALSE(parse_apt_scene_name("default").has_value());
  const auto a = parse_apt_scene_name("/data/x:y/apt.dat:KSEA:16L");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->path, "/data/x:y/apt.dat");
  EXPECT_EQ(a->icao, "KSEA");
  EXPECT_EQ(a->runway, "16L");
  const auto b = parse_apt_scene_name("earth.dat.gz:*");
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->path, "earth.dat.gz");
  EXPECT_EQ(b->icao, "*");
  EXPECT_THROW(parse_apt_scene_name("apt.dat:"), std::invalid_argument);
  EXPECT_THROW(parse_apt_scene_name("apt.dat:KSEA:16L:x"), std::invalid_argument);
  EXPECT_THROW(parse_apt_scene_name("apt.dat:*:16L"), std::invalid_argument);
}

}  // namespace
}  // namespace caligo::airports
