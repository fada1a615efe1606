// Labelled truth read from what labelling tools write: a PLY mesh with one colour per organ
// (face or vertex colours) is sampled on each triangle's barycentric grid, a cloud's label field
// is read as it is, and a mesh that cannot be truth is named in one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

#include "traits/io/ply_reader.hpp"
#include "traits/organs/labelled_truth.hpp"

namespace phenorig::traits {
namespace {

class TempPly {
 public:
  explicit TempPly(const std::string& text)
      : path_((std::filesystem::temp_directory_path() / ("phenorig-truth-" + std::to_string(getpid()) + "-" +
                                                         std::to_string(counter_++) + ".ply")).string()) {
    std::ofstream(path_) << text;
  }
  ~TempPly() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

// Two 1 cm squares side by side (x 0-1 cm and 1-2 cm), each two triangles; face colours given.
std::string TwoSquares(const std::string& face_header, const std::string& colour_a, const std::string& colour_b) {
  return "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 2\nproperty list uchar int vertex_indices\n" + face_header + "end_header\n"
         "0 0 0\n0.01 0 0\n0.02 0 0\n0 0.01 0\n0.01 0.01 0\n0.02 0.01 0\n"
         "4 0 1 4 3 " + colour_a + "\n4 1 2 5 4 " + colour_b + "\n";
}

TEST(LabelledTruth, AMeshWithAColourPerOrganIsSampledOnEveryTriangle) {
  const TempPly ply(TwoSquares("property uchar red\nproperty uchar green\nproperty uchar blue\n", "200 10 10", "10 200 10"));
  auto truth = ReadLabelledTruth(ply.path());
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->source, "mesh, 2 face colours (one per organ)");
  EXPECT_TRUE(truth->points.organ.empty()) << "colours name organs, not classes";
  // Each quad is two triangles with a 14.1 mm diagonal: at 1 mm, 15 steps, (16 x 17) / 2 = 136 points each.
  ASSERT_EQ(truth->points.xyz.size(), 4u * 136u);
  std::set<int> left, right;
  for (size_t i = 0; i < truth->points.xyz.size(); ++i) {
    const float x = truth->points.xyz[i].x();
    ASSERT_GE(x, -1e-6f);
    ASSERT_LE(x, 0.02f + 1e-6f);
    if (x < 0.0099f) left.insert(truth->points.instance[i]);
    if (x > 0.0101f) right.insert(truth->points.instance[i]);
  }
  ASSERT_EQ(left.size(), 1u);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_NE(*left.begin(), *right.begin()) << "two colours, two organs";
}

TEST(LabelledTruth, VertexColoursLabelATriangleByTheColourTwoOfItsCornersShare) {
  const TempPly ply(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nelement face 2\nproperty list uchar uint vertex_index\nend_header\n"
      "0 0 0 9 9 9\n0.01 0 0 9 9 9\n0 0.01 0 9 9 9\n0.01 0.01 0 1 2 3\n3 0 1 2\n3 1 3 2\n");
  auto truth = ReadLabelledTruth(ply.path());
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_EQ(truth->source, "mesh, 2 vertex colours (one per organ)");
  // The first triangle is all one colour; the second's corners are two of one and one of the
  // other, so it takes the first too: one organ.
  std::set<int> labels(truth->points.instance.begin(), truth->points.instance.end());
  EXPECT_EQ(labels.size(), 1u);
}

TEST(LabelledTruth, FaceOrganAndInstanceFieldsAreTakenBeforeColours) {
  const TempPly ply(TwoSquares("property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar organ\nproperty int instance\n",
                               "1 1 1 4 7", "1 1 1 2 0"));
  auto truth = ReadLabelledTruth(ply.path());
  ASSERT_TRUE(truth) << truth.error().message;
  ASSERT_EQ(truth->points.organ.size(), truth->points.xyz.size());
  for (size_t i = 0; i < truth->points.xyz.size(); ++i) {
    const bool left = truth->points.xyz[i].x() < 0.0099f, right = truth->points.xyz[i].x() > 0.0101f;
    const std::pair<int, int> label(truth->points.organ[i], truth->points.instance[i]);
    if (left) {
      EXPECT_EQ(label, std::make_pair(4, 7));
    }
    if (right) {
      EXPECT_EQ(label, std::make_pair(2, 0));
    }
  }
}

TEST(LabelledTruth, AHugeMeshIsSampledMoreCoarselyToStayWithinTheBound) {
  const TempPly ply(TwoSquares("property uchar red\nproperty uchar green\nproperty uchar blue\n", "200 10 10", "10 200 10"));
  auto truth = ReadLabelledTruth(ply.path(), {.max_mesh_points = 100});
  ASSERT_TRUE(truth) << truth.error().message;
  EXPECT_LE(truth->points.xyz.size(), 100u);
  EXPECT_GE(truth->points.xyz.size(), 12u) << "at least each triangle's corners";
}

TEST(LabelledTruth, AMeshThatCannotBeTruthIsNamedInOneLine) {
  const TempPly unlabelled(TwoSquares("", "", ""));
  auto a = ReadLabelledTruth(unlabelled.path());
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("a mesh with no labels"), std::string::npos) << a.error().message;
  EXPECT_EQ(a.error().message.find('\n'), std::string::npos);

  std::string bad_index = TwoSquares("property uchar red\nproperty uchar green\nproperty uchar blue\n", "1 1 1", "2 2 2");
  bad_index.replace(bad_index.find("4 1 2 5 4"), 9, "4 1 2 9 4");
  const TempPly bad(bad_index);
  auto b = ReadLabelledTruth(bad.path());
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("face triangle 2 names vertex 9 but there are 6 vertices"), std::string::npos) << b.error().message;
}

TEST(PlyFaces, BinaryFacesAreSplitIntoFansWithTheirScalars) {
  // Binary little endian: 5 vertices, one pentagon face with a float 'quality': 3 triangles.
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nproperty float quality\nend_header\n";
  for (int v = 0; v < 5; ++v) {
    const float xyz[3] = {static_cast<float>(std::cos(v * 1.2566)), static_cast<float>(std::sin(v * 1.2566)), 0};
    ply.append(reinterpret_cast<const char*>(xyz), 12);
  }
  ply.push_back(5);
  for (int32_t v = 0; v < 5; ++v) ply.append(reinterpret_cast<const char*>(&v), 4);
  const float quality = 0.5f;
  ply.append(reinterpret_cast<const char*>(&quality), 4);
  PlyFaces faces;
  auto cloud = ParsePly("pentagon.ply", ply, &faces);
  ASSERT_TRUE(cloud) << cloud.error().message;
  ASSERT_EQ(faces.triangles.size(), 3u);
  EXPECT_EQ(faces.triangles[2], (std::array<uint32_t, 3>{0, 3, 4}));
  EXPECT_EQ(faces.scalars.at("quality"), (std::vector<double>{0.5, 0.5, 0.5}));
  // Without a place for faces, the same file is read as its vertices.
  auto vertices_only = ParsePly("pentagon.ply", ply);
  ASSERT_TRUE(vertices_only);
  EXPECT_EQ(vertices_only->size(), 5u);
}

}  // namespace
}  // namespace phenorig::traits
