// Cloud files that lie: counts beyond the file, negative or absurd sizes, bodies that do not match
// their headers, truncation after the vertices, binary bytes in text. Each is refused in one
// printable line, quickly, and without allocating what the header claims. Also: our PCD reader
// against PCL's on the files PCL writes.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "temp_folder.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/io/pcd_reader.hpp"  // LzfDecompress

namespace phenorig::traits {
namespace {

class HostileClouds : public testing::TempFolderTest {
 protected:
  // The error for `bytes` as file `name`: one printable line, in well under the 20 s a hang
  // would take (a bound for a loaded 2-core machine, not a timing claim).
  std::string Refused(const std::string& name, const std::string& bytes) const {
    const std::string path = Write(name, bytes);
    const auto t0 = std::chrono::steady_clock::now();
    auto c = ReadCloud(path);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << name;
    if (c) return "read";
    const std::string& m = c.error().message;
    for (const char ch : m) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << name << ": not one printable line: " << m;
    return m.substr(path.size());
  }
};

std::string F(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";

TEST_F(HostileClouds, PlyCountsThatTheFileCannotHold) {
  EXPECT_NE(Refused("neg.ply", "ply\nformat ascii 1.0\nelement vertex -1\n" + kXyz + "end_header\n1 2 3\n").find("no valid count ('-1')"),
            std::string::npos);
  const std::string huge = "18446744073709551615";
  EXPECT_NE(Refused("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex " + huge + "\n" + kXyz + "end_header\n" +
                                    F(1) + F(2) + F(3))
                .find("declares " + huge + " rows but the file holds only 1"),
            std::string::npos);
  EXPECT_NE(Refused("hugea.ply", "ply\nformat ascii 1.0\nelement vertex " + huge + "\n" + kXyz + "end_header\n1 2 3\n")
                .find("holds only 1"),
            std::string::npos);
  EXPECT_NE(Refused("over.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n" + kXyz + "end_header\n").find("no valid count"),
            std::string::npos);
}

TEST_F(HostileClouds, PlyBodiesThatDoNotMatchTheirHeaders) {
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\n";
  std::string tri;
  for (int i = 0; i < 3; ++i) tri += F(float(i)) + F(0) + F(0);
  auto index = [](int32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string face = std::string(1, '\3') + index(0) + index(1) + index(2);
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + kXyz + faces + "end_header\n";
  EXPECT_EQ(Refused("whole.ply", head + tri + face + face), "read");
  EXPECT_NE(Refused("cutface.ply", head + tri + face + face.substr(0, 6)).find("element 'face': the header declares 2 rows but the file holds only 1"),
            std::string::npos);
  EXPECT_NE(Refused("tail.ply", head + tri + face + face + "garbage").find("bytes follow the last element ('face')"),
            std::string::npos);
  const std::string ahead = "ply\nformat ascii 1.0\nelement vertex 2\n" + kXyz + faces + "end_header\n";
  EXPECT_EQ(Refused("whole_a.ply", ahead + "0 0 0\n1 0 0\n3 0 1 1\n3 1 0 0\n"), "read");
  EXPECT_NE(Refused("cutface_a.ply", ahead + "0 0 0\n1 0 0\n3 0 1 1\n").find("element 'face': the header declares 2 rows"),
            std::string::npos);
  EXPECT_NE(Refused("listshort_a.ply", ahead + "0 0 0\n1 0 0\n3 0 1 1\n3 1 0\n").find("fewer items than its length"),
            std::string::npos);
  EXPECT_NE(Refused("wide_a.ply", ahead + "0 0 0 7\n1 0 0\n3 0 1 1\n3 1 0 0\n").find(":10 (element 'vertex' row 0): more values"),
            std::string::npos);
  EXPECT_NE(Refused("extra_a.ply", ahead + "0 0 0\n1 0 0\n3 0 1 1\n3 1 0 0\n5 5 5\n").find("bytes follow the last element"),
            std::string::npos);
  EXPECT_NE(Refused("word_a.ply", ahead + "0 zero 0\n1 0 0\n3 0 1 1\n3 1 0 0\n").find("'y' is missing or not a number"),
            std::string::npos);
}

TEST_F(HostileClouds, AVertexElementAfterTheFacesAndWithAListIsRead) {
  const std::string path = Write("late.ply",
                                 "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                                 "element vertex 2\nproperty float x\nproperty list uchar float tags\nproperty float y\n"
                                 "property float z\nend_header\n3 0 1 0\n1 2 9 9 2 3\n4 0 5 6\n");
  auto c = ReadCloud(path);
  ASSERT_TRUE(c) << c.error().message;
  ASSERT_EQ(c->size(), 2u);
  EXPECT_EQ(c->xyz[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(c->xyz[1], Eigen::Vector3f(4, 5, 6));
}

TEST_F(HostileClouds, BinaryBytesInAHeaderAreQuotedPrintably) {
  std::string junk = "ply\nformat ascii 1.0\nelement vertex 1\n\x01\x80\xff\x1b[2J\nend_header\n";
  EXPECT_NE(Refused("junk.ply", junk).find("unexpected header line '\\x01\\x80\\xff\\x1b[2J'"), std::string::npos);
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes(512, '\0');
    for (char& b : bytes) b = static_cast<char>(rng());
    EXPECT_NE(Refused("random.pcd", bytes), "read");
    EXPECT_NE(Refused("random.ply", "ply\n" + bytes), "read");
    EXPECT_NE(Refused("random.xyz", bytes), "read");
  }
}

TEST_F(HostileClouds, PcdHeadersThatLie) {
  const std::string fields = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  EXPECT_EQ(Refused("zero.pcd", ""), ": the file is empty");
  EXPECT_EQ(Refused("ok.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"), "read");
  EXPECT_NE(Refused("neg.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS -1\nDATA ascii\n1 2 3\n").find("POINTS must be one whole number"),
            std::string::npos);
  EXPECT_NE(Refused("sci.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1e3\nDATA ascii\n1 2 3\n").find("POINTS must be one whole number"),
            std::string::npos);
  EXPECT_NE(Refused("lie.pcd", fields + "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\nDATA binary\n" + F(1) + F(2) + F(3))
                .find("declares 4000000000 points of 12 bytes but the file holds 1"),
            std::string::npos);
  EXPECT_NE(Refused("liea.pcd", fields + "WIDTH 4000000000\nHEIGHT 1\nPOINTS 4000000000\nDATA ascii\n1 2 3\n").find("ends after 1"),
            std::string::npos);
  EXPECT_NE(Refused("mismatch.pcd", fields + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n").find("not WIDTH x HEIGHT"),
            std::string::npos);
  EXPECT_NE(Refused("size.pcd", "FIELDS x y z\nSIZE 4 4 4000000000\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n")
                .find("SIZE must be 1, 2, 4 or 8"),
            std::string::npos);
  EXPECT_NE(Refused("count.pcd", "FIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 4000000000\nWIDTH 1\nPOINTS 1\nDATA binary\n")
                .find("COUNT must be a whole number"),
            std::string::npos);
  EXPECT_NE(Refused("nodata.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n1 2 3\n").find("not a PCD header line"), std::string::npos);
  EXPECT_NE(Refused("nodata2.pcd", fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\n").find("no DATA line"), std::string::npos);
  EXPECT_NE(Refused("fields.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n").find("SIZE has 2"),
            std::string::npos);
  EXPECT_NE(Refused("ply.pcd", "ply\nformat ascii 1.0\nelement vertex 1\n" + kXyz + "end_header\n1 2 3\n").find("not a PCD header line: 'ply'"),
            std::string::npos);
  auto word = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string compressed = fields + "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary_compressed\n";
  EXPECT_NE(Refused("c0.pcd", compressed + word(0) + word(12)).find("holds no data"), std::string::npos);
  EXPECT_NE(Refused("c4.pcd", fields + "WIDTH 100\nHEIGHT 1\nDATA binary_compressed\n" + word(1) + word(1200) + "x")
                .find("1 compressed bytes cannot unpack to 1200"),
            std::string::npos);
  EXPECT_NE(Refused("c1.pcd", compressed + word(5) + word(12) + "\x1f" + "abcd").find("corrupt"), std::string::npos);
  EXPECT_NE(Refused("c2.pcd", compressed + word(100) + word(12) + "xx").find("file holds 2"), std::string::npos);
  EXPECT_NE(Refused("c3.pcd", compressed + word(0) + word(0)).find("unpacks to 0 bytes"), std::string::npos);
}

TEST_F(HostileClouds, LzfRefusesBackReferencesBeforeTheStartAndOverruns) {
  uint8_t out[8];
  const uint8_t literal[] = {2, 'a', 'b', 'c'};
  EXPECT_TRUE(LzfDecompress(literal, sizeof literal, out, 3));
  EXPECT_FALSE(LzfDecompress(literal, sizeof literal, out, 2)) << "more data than room";
  const uint8_t before_start[] = {0, 'a', 0x20, 5};  // copy 3 from 6 back, with 1 byte written
  EXPECT_FALSE(LzfDecompress(before_start, sizeof before_start, out, 4));
  const uint8_t repeat[] = {0, 'a', 0x20, 0};  // 'a', then 3 copies of the byte before
  ASSERT_TRUE(LzfDecompress(repeat, sizeof repeat, out, 4));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), 4), "aaaa");
}

TEST_F(HostileClouds, TextCloudsCutMidNumberOrHoldingBinary) {
  const std::string lines = "0.123456 0.234567 0.345678\n0.223456 0.334567 0.445678\n";
  EXPECT_EQ(Refused("whole.xyz", lines + "0.323456 0.434567 0.545678"), "read") << "no line end, but whole";
  EXPECT_NE(Refused("cut.xyz", lines + "0.323456 0.434567 0.54").find("ends mid-number"), std::string::npos);
  EXPECT_NE(Refused("cut2.xyz", lines + "0.323456 0.43").find("found 2 (the file ends mid-line"), std::string::npos);
  EXPECT_NE(Refused("nul.xyz", lines + std::string("0.1 0.2 0.3\0\n", 13)).find("a control byte (\\x00)"), std::string::npos);
  EXPECT_NE(Refused("nul.csv", std::string("x,y,z\n1,2,3\n4,\0,6\n", 19)).find(":3: a control byte"), std::string::npos);
  // Found by fuzz_cloud_xyz: a name twice filled one field with two values a point.
  EXPECT_NE(Refused("twice.csv", "x,q,z,y,q\n1,2,3,4,5\n").find("column 'q' appears twice (columns 2 and 5)"), std::string::npos);
}

// PCL writes each encoding; our reader gives back every field PCL reads, exactly.
TEST_F(HostileClouds, PcdAgreesWithPclOnWhatPclWrites) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> pc;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 500; ++i) {
    pcl::PointXYZRGBNormal p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng);
    p.r = static_cast<uint8_t>(rng()), p.g = static_cast<uint8_t>(rng()), p.b = static_cast<uint8_t>(rng());
    p.normal_x = u(rng), p.normal_y = u(rng), p.normal_z = u(rng), p.curvature = u(rng);
    pc.push_back(p);
  }
  pc.width = 50, pc.height = 10;  // organised, as a depth camera writes
  pcl::PCDWriter w;
  for (const int encoding : {0, 1, 2}) {
    const std::string path = (dir_ / ("pcl" + std::to_string(encoding) + ".pcd")).string();
    ASSERT_EQ(encoding == 0 ? w.writeASCII(path, pc, 9) : encoding == 1 ? w.writeBinary(path, pc) : w.writeBinaryCompressed(path, pc), 0);
    pcl::PointCloud<pcl::PointXYZRGBNormal> theirs;
    ASSERT_EQ(pcl::io::loadPCDFile(path, theirs), 0);
    auto ours = ReadCloud(path);
    ASSERT_TRUE(ours) << ours.error().message;
    ASSERT_EQ(ours->size(), theirs.size());
    for (size_t i = 0; i < theirs.size(); ++i) {
      const auto& t = theirs[i];
      ASSERT_EQ(ours->xyz[i], Eigen::Vector3f(t.x, t.y, t.z)) << encoding << " point " << i;
      ASSERT_EQ(ours->rgb[i], (std::array<uint8_t, 3>{t.r, t.g, t.b})) << encoding << " point " << i;
      ASSERT_EQ(ours->normals[i], Eigen::Vector3f(t.normal_x, t.normal_y, t.normal_z)) << encoding;
      ASSERT_EQ(ours->scalars.at("curvature")[i], t.curvature) << encoding;
    }
  }
}

}  // namespace
}  // namespace phenorig::traits
