#include "caligo/calligraphic/ilda.hpp"

#include "caligo/calligraphic/results.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace caligo::calligraphic {
namespace {

const std::string kData = CALIGO_TEST_DATA_DIR;

// The acceptance check: the public ILDA test pattern holds 1191 points, 467 of them blanked.
TEST(Ilda, ReadsThePublicTestPattern) {
  const IldaFile f = read_ilda(kData + "/ILDA12K.ild");
  ASSERT_EQ(f.frames.size(), 1u);
  EXPECT_EQ(f.frames[0].format, 0);
  EXPECT_EQ(f.frames[0].points.size(), 1191u);
  int blanked = 0;
  for (const IldaPoint& p : f.frames[0].points) blanked += p.blanked ? 1 : 0;
  EXPECT_EQ(blanked, 467);
  EXPECT_TRUE(f.frames[0].points.back().last);
  EXPECT_EQ(f.frames[0].name, "ILDA 12K");
}

Field sample_field() {
  Field f;
  for (int i = 0; i < 5; ++i) {
    FieldPoint p;
    p.light_id = static_cast<std::uint32_t>(i);
    p.dac_x = static_cast<std::int16_t>(-30000 + 12000 * i);
    p.dac_y = static_cast<std::int16_t>(1000 * i - 2000);
    p.code = static_cast<std::uint16_t>(4000 * i + 17);
    f.points.push_back(p);
  }
  return f;
}

// True colour: the code's grey level shared as the guns share the beam.
TEST(Ilda, ExportCarriesEachPointsColour) {
  Field f = sample_field();
  f.points[1].code = 25700;  // grey 100
  f.points[1].colour.gun = {65535, 32768, 0};
  f.points[2].code = 257;  // grey 1: the full gun stays lit, the half one rounds to 1, off is 0
  f.points[2].colour.gun = {0, 32768, 65535};
  const IldaFrame frame = field_to_ilda(f, "colour", 0, 1);
  const IldaPoint& white = frame.points[7];  // code 12017: grey 46
  EXPECT_EQ(white.r, 46);
  EXPECT_EQ(white.g, 46);
  EXPECT_EQ(white.b, 46);
  const IldaPoint& orange = frame.points[3];
  EXPECT_EQ(orange.r, 100);
  EXPECT_EQ(orange.g, 50);
  EXPECT_EQ(orange.b, 0);
  const IldaPoint& dim = frame.points[5];
  EXPECT_EQ(dim.r, 0);
  EXPECT_EQ(dim.g, 1);
  EXPECT_EQ(dim.b, 1);
  const std::vector<std::uint8_t> bytes = encode_ilda(std::vector<IldaFrame>{frame});
  EXPECT_EQ(decode_ilda(bytes, "memory").frames.at(0), frame);
}

TEST(Ilda, OwnExportReadsBackIdentically) {
  const IldaFrame frame = field_to_ilda(sample_field(), "field 1", 0, 1);
  EXPECT_EQ(frame.points.size(), 10u);  // a blanked move and a lit dwell per point
  EXPECT_TRUE(frame.points[0].blanked);
  EXPECT_FALSE(frame.points[1].blanked);
  EXPECT_TRUE(frame.points.back().last);
  const IldaFrame frames[] = {frame, field_to_ilda(Field{}, "empty", 1, 2)};
  const std::vector<std::uint8_t> bytes = encode_ilda(frames);
  const IldaFile back = decode_ilda(bytes, "memory");
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_EQ(back.frames[0], frames[0]);
  EXPECT_EQ(back.frames[1], frames[1]);
  // Exact bytes of the first header: "ILDA", 0 0 0, format 5, name, company, 10 records.
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "ILDA");
  EXPECT_EQ(bytes[7], 5);
  EXPECT_EQ(std::string(bytes.begin() + 8, bytes.begin() + 16), "field 1 ");
  EXPECT_EQ(std::string(bytes.begin() + 16, bytes.begin() + 24), "caligo  ");
  EXPECT_EQ(bytes[24], 0);
  EXPECT_EQ(bytes[25], 10);
  // The first record: x = -30000 big-endian, y = -2000, status blanked.
  EXPECT_EQ(bytes[32], 0x8a);
  EXPECT_EQ(bytes[33], 0xd0);
  EXPECT_EQ(bytes[34], 0xf8);
  EXPECT_EQ(bytes[35], 0x30);
  EXPECT_EQ(bytes[36], 0x40);
  // Ends with an empty header.
  EXPECT_EQ(bytes.size(), 32 + 10 * 8 + 32 + 1 * 8 + 32u);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("caligo_" + std::to_string(getpid()) + ".ild"))
          .string();
  write_ilda(path, frames);
  EXPECT_EQ(read_ilda(path).frames[0], frames[0]);
  std::filesystem::remove(path);
}

TEST(Ilda, HostileFilesAreNamedErrors) {
  EXPECT_THROW((void)read_ilda("/nonexistent.ild"), IldaError);
  EXPECT_THROW((void)decode_ilda({}, "empty"), IldaError);
  std::vector<std::uint8_t> bytes =
      encode_ilda(std::vector<IldaFrame>{field_to_ilda(sample_field(), "f", 0, 1)});
  // Truncated records.
  EXPECT_THROW((void)decode_ilda(std::span(bytes.data(), 40), "cut"), IldaError);
  // Truncated header.
  EXPECT_THROW((void)decode_ilda(std::span(bytes.data(), 20), "cut"), IldaError);
  // Unknown format.
  std::vector<std::uint8_t> bad = bytes;
  bad[7] = 3;
  try {
    (void)decode_ilda(bad, "bad.ild");
    ADD_FAILURE();
  } catch (const IldaError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ild: byte 7: unknown format code 3"),
              std::string::npos)
        << e.what();
  }
  bad = bytes;
  bad[0] = 'X';
  EXPECT_THROW((void)decode_ilda(bad, "bad"), IldaError);
  // A file without the end header still reads.
  const std::vector<std::uint8_t> open_end(bytes.begin(), bytes.end() - 32);
  EXPECT_EQ(decode_ilda(open_end, "open").frames.size(), 1u);
}

// `ilda info`: points and blanked points counted over the frames, one format or the list met.
TEST(IldaFileResult, CountsEveryFramesPointsAndListsTheFormatsMet) {
  IldaFile file;
  IldaFrame a, b;
  a.format = 5;
  a.points = {IldaPoint{.blanked = true}, IldaPoint{}, IldaPoint{}};
  b.format = 1;
  b.points = {IldaPoint{.blanked = true}};
  file.frames = {a, b, a};
  file.palette = {{1, 2, 3}, {4, 5, 6}};
  const Result r = ilda_file_result("x.ild", file);
  EXPECT_EQ(r["frames"], 3);
  EXPECT_EQ(r["points"], 7);
  EXPECT_EQ(r["blanked"], 3);
  EXPECT_EQ(r["format"], Result({5, 1}));
  EXPECT_EQ(r["palette_colours"], 2);
  file.frames = {a};
  EXPECT_EQ(ilda_file_result("x.ild", file)["format"], 5);
}

}  // namespace
}  // namespace caligo::calligraphic
