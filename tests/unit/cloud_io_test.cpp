// Point-cloud I/O: each PLY flavour and PCD encoding a scanner writes, round trips, and each kind
// of bad input with its message.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "temp_folder.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::traits {
namespace {

class CloudIo : public testing::TempFolderTest {
 protected:
  std::string Error(const std::string& path, ReadOptions o = {}) const {
    auto c = ReadCloud(path, o);
    return c ? "read" : c.error().message.substr(path.size());
  }
};

template <class T>
std::string Bytes(T v, bool big_endian = false) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  if (big_endian) std::reverse(s.begin(), s.end());
  return s;
}

TEST_F(CloudIo, AsciiPlyWithColourNormalsAndExtraFields) {
  const std::string path = Write("a.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                 "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                 "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                 "property float label\nend_header\n"
                                 "0.1 0.2 0.3 0 0 1 10 20 30 7\n1 2 3 1 0 0 200 100 50 9\n");
  auto c = ReadCloud(path);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 2u);
  EXPECT_FLOAT_EQ(c->xyz[1].z(), 3.0f);
  ASSERT_TRUE(c->has_rgb());
  EXPECT_EQ(c->rgb[1], (std::array<uint8_t, 3>{200, 100, 50}));
  ASSERT_TRUE(c->has_normals());
  EXPECT_FLOAT_EQ(c->normals[0].z(), 1.0f);
  EXPECT_FLOAT_EQ(c->scalars.at("label")[1], 9.0f);
}

TEST_F(CloudIo, BinaryPlyOfEitherByteOrderWithDoubles) {
  for (bool big : {false, true}) {
    std::string body;
    for (int i = 0; i < 3; ++i) body += Bytes(0.5 * i, big) + Bytes(-1.25, big) + Bytes(2.0 + i, big);
    const std::string path = Write(big ? "be.ply" : "le.ply",
                                   std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                                       " 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                                       "property double z\nend_header\n" + body);
    auto c = ReadCloud(path);
    ASSERT_TRUE(c) << c.error().message;
    ASSERT_EQ(c->size(), 3u);
    EXPECT_FLOAT_EQ(c->xyz[2].x(), 1.0f) << (big ? "big" : "little") << " endian";
    EXPECT_FLOAT_EQ(c->xyz[2].y(), -1.25f);
    EXPECT_FLOAT_EQ(c->xyz[2].z(), 4.0f);
  }
}

TEST_F(CloudIo, PackedRgbReadsAsColourOnEveryPath) {
  // PCL writes colour as one 4-byte "rgb" field; our binary reader unpacks it as the PCL path does.
  const uint32_t packed = (200u << 16) | (100u << 8) | 50u;
  float as_float;
  std::memcpy(&as_float, &packed, 4);
  const std::string binary = Write("p.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                                            "property float y\nproperty float z\nproperty float rgb\nend_header\n" +
                                                Bytes(1.f) + Bytes(2.f) + Bytes(3.f) + Bytes(as_float));
  auto c = ReadCloud(binary);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_TRUE(c->has_rgb());
  EXPECT_EQ(c->rgb[0], (std::array<uint8_t, 3>{200, 100, 50}));
  EXPECT_EQ(c->scalars.count("rgb"), 0u) << "colour, not a scalar field";
}

TEST_F(CloudIo, PlantEyeFieldsBecomeScalars) {
  std::string body;
  for (int i = 0; i < 4; ++i)
    body += Bytes(float(i)) + Bytes(0.f) + Bytes(0.3f) + Bytes(uint16_t(1000 + i)) + Bytes(float(i * 0.01)) + Bytes(int32_t(i / 2));
  const std::string path = Write("planteye.ply",
                                 "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                                 "property float y\nproperty float z\nproperty ushort intensity\nproperty float xpos\n"
                                 "property int profile\nend_header\n" + body);
  auto c = ReadCloud(path);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_FLOAT_EQ(c->scalars.at("intensity")[3], 1003.0f);
  EXPECT_FLOAT_EQ(c->scalars.at("xpos")[2], 0.02f);
  EXPECT_FLOAT_EQ(c->scalars.at("profile")[3], 1.0f);
}

TEST_F(CloudIo, PcdInEveryEncoding) {
  pcl::PointCloud<pcl::PointXYZRGB> pc;
  for (int i = 0; i < 100; ++i) {
    pcl::PointXYZRGB p;
    p.x = i * 0.01f, p.y = 1, p.z = 2;
    p.r = 10, p.g = static_cast<uint8_t>(i), p.b = 30;
    pc.push_back(p);
  }
  pcl::PCDWriter w;
  ASSERT_EQ(w.writeASCII(Path("a.pcd"), pc), 0);
  ASSERT_EQ(w.writeBinary(Path("b.pcd"), pc), 0);
  ASSERT_EQ(w.writeBinaryCompressed(Path("c.pcd"), pc), 0);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    auto c = ReadCloud(Path(name));
    ASSERT_TRUE(c) << c.error().message;
    ASSERT_EQ(c->size(), 100u) << name;
    EXPECT_NEAR(c->xyz[42].x(), 0.42f, 1e-6) << name;
    EXPECT_EQ(c->rgb[42], (std::array<uint8_t, 3>{10, 42, 30})) << name;
  }
}

TEST_F(CloudIo, OurPlyRoundTripsEveryField) {
  Cloud c;
  for (int i = 0; i < 1000; ++i) {
    c.xyz.emplace_back(i * 1e-3f, std::sin(i * 0.1f), -0.5f);
    c.normals.emplace_back(0, 0, 1);
    c.rgb.push_back({static_cast<uint8_t>(i), 2, 3});
  }
  c.scalars["roughness"] = std::vector<float>(1000, 0.25f);
  c.scalars["label"] = std::vector<float>(1000, 3.0f);
  ASSERT_TRUE(WritePly(Path("out.ply"), c));
  auto back = ReadCloud(Path("out.ply"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 1000u);
  EXPECT_EQ(back->xyz[777], c.xyz[777]);
  EXPECT_EQ(back->rgb[255], c.rgb[255]);
  EXPECT_EQ(back->normals[5], c.normals[5]);
  EXPECT_EQ(back->scalars.at("roughness")[9], 0.25f);
  EXPECT_EQ(back->scalars.at("label")[9], 3.0f);
  EXPECT_FALSE(std::filesystem::exists(Path("out.ply.tmp")));
}

TEST_F(CloudIo, CsvRoundTripsEveryField) {
  Cloud c;
  for (int i = 0; i < 100; ++i) {
    c.xyz.emplace_back(i * 1e-3f, 0.5f, -0.25f);
    c.rgb.push_back({static_cast<uint8_t>(i), 2, 3});
  }
  c.scalars["label"] = std::vector<float>(100, 4.0f);
  ASSERT_TRUE(WriteCloud(Path("out.csv"), c));
  auto back = ReadCloud(Path("out.csv"));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 100u);
  EXPECT_EQ(back->xyz[77], c.xyz[77]) << "9 significant digits carry a float exactly";
  EXPECT_EQ(back->rgb[42], c.rgb[42]);
  EXPECT_EQ(back->scalars.at("label")[3], 4.0f);
}

TEST_F(CloudIo, TruncatedBinaryPlyNamesTheElementAndCount) {
  std::string body;
  for (int i = 0; i < 5; ++i) body += Bytes(1.f) + Bytes(2.f) + Bytes(3.f);
  const std::string path = Write("cut.ply",
                                 "ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n" + body.substr(0, body.size() - 2));
  EXPECT_EQ(Error(path), ": element 'vertex': the header declares 10 rows but the file holds only 4 (truncated file?)");
}

TEST_F(CloudIo, AsciiHeaderThatLiesAboutItsCount) {
  const std::string path = Write("lie.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n1 2 3\n4 5 6\n");
  EXPECT_EQ(Error(path), ": element 'vertex': the header declares 5 rows but the file holds only 2 (truncated file?)");
}

TEST_F(CloudIo, BadHeadersAreNamedByLine) {
  EXPECT_EQ(Error(Write("x.ply", "plx\n")), ":1: not a PLY file (the first line is not 'ply')");
  EXPECT_EQ(Error(Write("y.ply", "ply\nformat ascii 1.0\nelement vertex many\n")),
            ":3: element 'vertex' has no valid count ('many'): a count is a whole number, 0 or more");
  EXPECT_EQ(Error(Write("z.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n0\n")),
            ":4: unknown property type 'float128' for 'x'");
  EXPECT_EQ(Error(Write("h.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")),
            ": the PLY header has no end_header line (truncated, or not a PLY file)");
}

TEST_F(CloudIo, NonFiniteCoordinatesAreDroppedWithACountOrRefused) {
  const std::string path = Write("nan.ply",
                                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n1 2 3\nnan 0 0\n4 inf 6\n");
  ReadReport report;
  auto c = ReadCloud(path, {}, &report);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->size(), 1u);
  EXPECT_EQ(report.non_finite_dropped, 2u);
  EXPECT_EQ(Error(path, {.drop_non_finite = false, .columns = ""}),
            ": 2 points have NaN or infinite coordinates (the first is point 1); allow dropping them to go on");
}

TEST_F(CloudIo, EmptyMissingAndUnknownFiles) {
  EXPECT_EQ(Error(Write("e.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n")),
            ": the cloud has no points");
  EXPECT_EQ(Error(Write("noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                   "end_header\n1 2\n")),
            ": the points have no x, y and z properties");
  EXPECT_EQ(Error(Path("absent.ply")), ": no such file");
  EXPECT_EQ(Error(Write("a.obj", "v 1 2 3\n")), ": unknown point cloud format '.obj' (use .ply, .pcd, .las, .xyz, .csv or .txt)");
  EXPECT_NE(Error(Write("bad.pcd", "# .PCD v0.7\nFIELDS x y z\nPOINTS 10\nDATA ascii\n1 2 3\n")), "read");
}

TEST_F(CloudIo, TextCloudsByCountHeaderOrSpec) {
  auto plain = ReadCloud(Write("a.xyz", "0 0 0\n1 2 3\n"));
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->xyz[1], Eigen::Vector3f(1, 2, 3));
  auto coloured = ReadCloud(Write("b.csv", "1,2,3,10,20,30\n4,5,6,40,50,60\n"));
  ASSERT_TRUE(coloured) << coloured.error().message;
  EXPECT_EQ(coloured->rgb[1], (std::array<uint8_t, 3>{40, 50, 60}));
  auto header = ReadCloud(Write("c.csv", "x;y;z;intensity\n1;2;3;0.5\n"));
  ASSERT_TRUE(header) << header.error().message;
  EXPECT_FLOAT_EQ(header->scalars.at("intensity")[0], 0.5f);
  auto spec = ReadCloud(Write("d.txt", "7 1 2 3 99\n"), {.columns = "id,x,y,z,_"});
  ASSERT_TRUE(spec) << spec.error().message;
  EXPECT_EQ(spec->xyz[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_FLOAT_EQ(spec->scalars.at("id")[0], 7.0f);
}

TEST_F(CloudIo, TextCloudErrorsNameLineAndColumn) {
  EXPECT_EQ(Error(Write("e.csv", "1,2,3\n4,5\n")), ":2: expected 3 values, found 2");
  EXPECT_EQ(Error(Write("f.csv", "1,2,3\n4,abc,6\n")), ":2: 'abc' in column 2 (y) is not a number");
  EXPECT_EQ(Error(Write("g.xyz", "1 2 3 4\n")), ":1: 4 columns and no header: give a column spec (e.g. x,y,z,_,intensity)");
  EXPECT_EQ(Error(Write("h.csv", "a,b,c\n1,2,3\n")),
            ": the columns (3) need x, y and z; give a column spec such as x,y,z,_,intensity");
  EXPECT_EQ(Error(Write("i.xyz", "# nothing here\n")), ": the cloud has no points");
}

}  // namespace
}  // namespace phenorig::traits
