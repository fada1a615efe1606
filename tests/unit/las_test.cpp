// LAS: files built here field by field from the ASPRS specification (offsets typed from its
// tables, not from the reader's), every point format 0-10, LAS 1.2 to 1.4 with VLRs and EVLRs,
// field coordinates kept exact, round trips through our writer, and each kind of bad input.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "traits/io/cloud_io.hpp"
#include "temp_folder.hpp"
#include "traits/io/las.hpp"

namespace phenorig::traits {
namespace {

template <class T>
void At(std::string& s, size_t offset, T v) {
  if (s.size() < offset + sizeof v) s.resize(offset + sizeof v, '\0');
  std::memcpy(s.data() + offset, &v, sizeof v);
}

struct TestPoint {
  int32_t x, y, z;
  uint16_t intensity = 0;
  uint8_t return_number = 1, returns = 1, classification = 0;
  uint16_t r = 0, g = 0, b = 0, nir = 0;
};

// Record lengths of formats 0-10 (LAS 1.4 R15, tables 7-17).
const uint16_t kRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

std::string Record(int format, const TestPoint& p) {
  std::string r(kRecord[format], '\0');
  At<int32_t>(r, 0, p.x), At<int32_t>(r, 4, p.y), At<int32_t>(r, 8, p.z);
  At<uint16_t>(r, 12, p.intensity);
  if (format < 6) {
    At<uint8_t>(r, 14, static_cast<uint8_t>(p.return_number | (p.returns << 3)));
    At<uint8_t>(r, 15, p.classification);
  } else {
    At<uint8_t>(r, 14, static_cast<uint8_t>(p.return_number | (p.returns << 4)));
    At<uint8_t>(r, 16, p.classification);
  }
  const int rgb = format == 2 ? 20 : (format == 3 || format == 5) ? 28 : (format == 7 || format == 8 || format == 10) ? 30 : -1;
  if (rgb >= 0) At<uint16_t>(r, rgb, p.r), At<uint16_t>(r, rgb + 2, p.g), At<uint16_t>(r, rgb + 4, p.b);
  if (format == 8 || format == 10) At<uint16_t>(r, 36, p.nir);
  return r;
}

struct TestFile {
  int minor = 2, format = 0;
  double scale = 0.001;
  double offset[3] = {500000, 5000000, 0};
  std::vector<TestPoint> points;
  std::string vlrs;  // whole VLRs
  uint32_t vlr_count = 0;
  std::string evlrs;
  uint32_t evlr_count = 0;
  int64_t count_override = -1;
};

std::string Vlr(const std::string& user, uint16_t id, const std::string& body) {
  std::string v(54, '\0');
  std::memcpy(v.data() + 2, user.data(), user.size());
  At<uint16_t>(v, 18, id);
  At<uint16_t>(v, 20, static_cast<uint16_t>(body.size()));
  return v + body;
}

std::string Build(const TestFile& f) {
  const uint16_t header = f.minor == 4 ? 375 : f.minor == 3 ? 235 : 227;
  std::string h(header, '\0');
  std::memcpy(h.data(), "LASF", 4);
  At<uint8_t>(h, 24, 1), At<uint8_t>(h, 25, static_cast<uint8_t>(f.minor));
  std::memcpy(h.data() + 58, "hand-built", 10);
  At<uint16_t>(h, 94, header);
  At<uint32_t>(h, 96, static_cast<uint32_t>(header + f.vlrs.size()));
  At<uint32_t>(h, 100, f.vlr_count);
  At<uint8_t>(h, 104, static_cast<uint8_t>(f.format));
  At<uint16_t>(h, 105, kRecord[f.format]);
  const uint64_t n = f.count_override >= 0 ? static_cast<uint64_t>(f.count_override) : f.points.size();
  At<uint32_t>(h, 107, f.minor == 4 && f.format >= 6 ? 0u : static_cast<uint32_t>(n));
  for (int a = 0; a < 3; ++a) At<double>(h, 131 + 8 * a, f.scale), At<double>(h, 155 + 8 * a, f.offset[a]);
  std::string body;
  for (const auto& p : f.points) body += Record(f.format, p);
  if (f.minor == 4) {
    At<uint64_t>(h, 247, n);
    if (f.evlr_count > 0) At<uint64_t>(h, 235, header + f.vlrs.size() + body.size()), At<uint32_t>(h, 243, f.evlr_count);
  }
  return h + f.vlrs + body + f.evlrs;
}

class Las : public testing::TempFolderTest {
 protected:
  std::string Error(const std::string& name, const std::string& bytes) const {
    auto c = ReadCloud(Write(name, bytes));
    return c ? "read" : c.error().message;
  }
};

TEST_F(Las, EveryPointFormatIsReadWithItsFields) {
  for (int format = 0; format <= 10; ++format) {
    TestFile f;
    f.minor = format >= 6 ? 4 : 2;
    f.format = format;
    // UTM 14N near 500 km east, 5000 km north: metres to the millimetre.
    f.points = {{123456, 789012, 250345, 900, 1, 2, 2, 65535, 32768, 0, 4096},
                {123457, 789013, 250346, 0, 2, 2, 5, 256, 512, 1024, 0}};
    auto c = ReadCloud(Write("f" + std::to_string(format) + ".las", Build(f)));
    ASSERT_TRUE(c) << "format " << format << ": " << c.error().message;
    ASSERT_EQ(c->size(), 2u);
    // Float positions about an origin near the points: within float's step over a plot's
    // extent (under 8e-6 m below 100 m), so 1e-5 m.
    const Eigen::Vector3d p = c->World(0);
    EXPECT_NEAR(p.x(), 500123.456, 1e-5) << format;
    EXPECT_NEAR(p.y(), 5000789.012, 1e-5) << format;
    EXPECT_NEAR(p.z(), 250.345, 1e-5) << format;
    EXPECT_NEAR((c->World(1) - c->World(0)).norm(), std::sqrt(3.0) * 1e-3, 1e-5) << "1 mm steps kept";
    EXPECT_EQ(c->scalars.at("classification")[0], 2) << format;
    EXPECT_EQ(c->scalars.at("classification")[1], 5) << format;
    EXPECT_EQ(c->scalars.at("return_number")[1], 2) << format;
    EXPECT_EQ(c->scalars.at("number_of_returns")[0], 2) << format;
    EXPECT_EQ(c->scalars.at("intensity")[0], 900) << format;
    EXPECT_EQ(c->scalars.count("user_data"), 0u) << "a field that is 0 everywhere is left out";
    const bool colour = format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
    ASSERT_EQ(c->has_rgb(), colour) << format;
    if (colour) {  // 16-bit channels (values above 255 present) to 8 bits
      EXPECT_EQ(c->rgb[0][0], 255);
      EXPECT_EQ(c->rgb[0][1], 128);
      EXPECT_EQ(c->rgb[1][2], 4);
    }
    EXPECT_EQ(c->scalars.count("nir"), format == 8 || format == 10 ? 1u : 0u) << format;
  }
}

TEST_F(Las, EightBitColoursInSixteenBitFieldsAreKeptAsTheyAre) {
  TestFile f;
  f.format = 2;
  f.points = {{0, 0, 0, 0, 1, 1, 1, 200, 100, 50}, {1, 0, 0, 0, 1, 1, 1, 255, 0, 10}};
  auto c = ReadCloud(Write("rgb8.las", Build(f)));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->rgb[0][0], 200);
  EXPECT_EQ(c->rgb[0][2], 50);
  EXPECT_EQ(c->rgb[1][0], 255);
}

TEST_F(Las, TheCrsComesFromTheWktRecordOrTheGeoTiffKeys) {
  TestFile f;
  f.points = {{0, 0, 0}};
  // GeoKeyDirectory: version 1.1.0, 2 keys: GTModelType = projected, ProjectedCSType = 32614.
  const uint16_t keys[] = {1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32614};
  f.vlrs = Vlr("LASF_Projection", 34735, std::string(reinterpret_cast<const char*>(keys), sizeof keys));
  f.vlr_count = 1;
  auto c = ReadCloud(Write("keys.las", Build(f)));
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->crs, "EPSG:32614");

  // LAS 1.4: the WKT in an extended VLR after the points.
  TestFile g;
  g.minor = 4;
  g.format = 6;
  g.points = {{0, 0, 0}, {1000, 0, 0}};
  const std::string wkt = "PROJCS[\"WGS 84 / UTM zone 14N\",AUTHORITY[\"EPSG\",\"32614\"]]";
  std::string e(60, '\0');
  std::memcpy(e.data() + 2, "LASF_Projection", 15);
  At<uint16_t>(e, 18, 2112);
  At<uint64_t>(e, 20, wkt.size() + 1);
  g.evlrs = e + wkt + '\0';
  g.evlr_count = 1;
  auto d = ReadCloud(Write("wkt.las", Build(g)));
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->crs, wkt);
  EXPECT_EQ(d->size(), 2u);
}

TEST_F(Las, WhatWeWriteReadsBackExactToTheMillimetre) {
  Cloud c;
  c.origin = {500000, 5000000, 0};
  c.crs = "EPSG:32614";
  for (int i = 0; i < 1000; ++i) {
    c.xyz.emplace_back(0.001f * i + 123.456f, 456.789f - 0.002f * i, 250.0f + 0.0005f * i);
    c.rgb.push_back({static_cast<uint8_t>(i), 7, static_cast<uint8_t>(255 - i % 256)});
  }
  c.scalars["classification"].assign(1000, 2);
  c.scalars["classification"][3] = 5;
  c.scalars["intensity"].assign(1000, 1234);
  const std::string path = (dir_ / "out.las").string();
  ASSERT_TRUE(WriteCloud(path, c));
  LasInfo info;
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto back = ParseLas(path, bytes, &info);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(info.version_minor, 2);
  EXPECT_EQ(info.point_format, 2);
  EXPECT_EQ(info.software, "phenorig");
  ASSERT_EQ(back->size(), 1000u);
  EXPECT_EQ(back->crs, "EPSG:32614");
  for (size_t i = 0; i < 1000; ++i) {
    const Eigen::Vector3d want = c.World(i), got = back->World(i);
    // On the 1 mm grid: each coordinate within half a step of what was written.
    EXPECT_LE((want - got).cwiseAbs().maxCoeff(), 0.0005 + 1e-6) << i;
    EXPECT_EQ(back->rgb[i], c.rgb[i]) << i;
  }
  EXPECT_EQ(back->scalars.at("classification")[3], 5);
  EXPECT_EQ(back->scalars.at("intensity")[999], 1234);
  // Read and written again, the integers are the same: exact at the header's scale.
  const std::string again = (dir_ / "again.las").string();
  ASSERT_TRUE(WriteCloud(again, *back));
  auto twice = ReadCloud(again);
  ASSERT_TRUE(twice);
  for (size_t i = 0; i < 1000; ++i) EXPECT_EQ(twice->World(i), back->World(i)) << i;
}

TEST_F(Las, FieldCoordinatesStayExactThroughPlyAndCsv) {
  Cloud c;
  c.origin = {712345, 4934567, 180};
  for (int i = 0; i < 100; ++i) c.xyz.emplace_back(0.0013f * i, 0.0021f * i, 0.0007f * i);
  for (const std::string name : {"field.ply", "field.csv"}) {
    const std::string path = (dir_ / name).string();
    ASSERT_TRUE(WriteCloud(path, c));
    auto back = ReadCloud(path);
    ASSERT_TRUE(back) << back.error().message;
    ASSERT_EQ(back->size(), 100u);
    // PLY keeps doubles; CSV prints 0.1 mm. Float alone would round these to 0.5 m.
    for (size_t i = 0; i < 100; ++i) EXPECT_LE((back->World(i) - c.World(i)).cwiseAbs().maxCoeff(), 1e-4) << name << " " << i;
    EXPECT_GT(back->origin.y(), 4e6) << name << ": the reader gave the points an origin";
  }
}

TEST_F(Las, BadFilesAreNamedInOneLine) {
  TestFile f;
  f.format = 3;
  for (int i = 0; i < 10; ++i) f.points.push_back({i, i, i});
  const std::string good = Build(f);
  ASSERT_EQ(Error("good.las", good), "read");

  const std::string cut = good.substr(0, good.size() - 40);
  EXPECT_NE(Error("cut.las", cut).find("promises 10 points of 34 bytes, but only 8 whole records"), std::string::npos)
      << Error("cut.las", cut);
  EXPECT_NE(Error("cut.las", cut).find("point 9 is the first missing"), std::string::npos);

  TestFile lying = f;
  lying.count_override = 7;
  EXPECT_NE(Error("low.las", Build(lying)).find("3 more point records than the header's 7"), std::string::npos)
      << Error("low.las", Build(lying));

  std::string laz = good;
  laz[104] = static_cast<char>(3 | 0x80);
  EXPECT_NE(Error("plot.laz", laz).find("LAZ (compressed LAS) is not read here: decompress it"), std::string::npos);
  TestFile zipped = f;
  zipped.vlrs = Vlr("laszip encoded", 22204, std::string(34, '\0'));
  zipped.vlr_count = 1;
  EXPECT_NE(Error("zipped.las", Build(zipped)).find("LAZ"), std::string::npos);

  std::string short_record = good;
  short_record[105] = 20;
  EXPECT_NE(Error("rec.las", short_record).find("record length 20 is shorter than format 3's 34 bytes"), std::string::npos);

  std::string v2 = good;
  v2[24] = 2;
  EXPECT_NE(Error("v2.las", v2).find("LAS version 2.2 is not supported"), std::string::npos);
  EXPECT_NE(Error("text.las", "x y z\n1 2 3\n").find("not a LAS file"), std::string::npos);
  EXPECT_NE(Error("tiny.las", good.substr(0, 100)).find("truncated LAS header"), std::string::npos);

  TestFile vlr_past = f;
  vlr_past.vlrs = Vlr("someone", 1, std::string(10, 'x'));
  vlr_past.vlr_count = 2;  // the second does not exist
  EXPECT_NE(Error("vlr.las", Build(vlr_past)).find("variable-length record 2 of 2 runs past"), std::string::npos)
      << Error("vlr.las", Build(vlr_past));

  std::string no_scale = good;
  std::memset(no_scale.data() + 131, 0, 8);
  EXPECT_NE(Error("scale.las", no_scale).find("scale factors or offsets are not usable"), std::string::npos);

  std::string format_11 = good;
  format_11[104] = 11;
  EXPECT_NE(Error("f11.las", format_11).find("point format 11 is not defined"), std::string::npos);
}

}  // namespace
}  // namespace phenorig::traits
