// Field clouds through the commands as a user runs them: a plot's LAS in UTM coordinates
// converted to PLY and back with its millimetres, `phenorig roughness` with its keys and its
// labelled cloud, and bad LAS named in one line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;
namespace traits = phenorig::traits;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";

class FieldCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("phenorig-field-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    // A 2 x 1 m plot canopy on a 1 cm grid: a wavy top 0.4-0.6 m above the ground at 182 m,
    // east of 712 km and north of 4934 km (UTM zone 14N).
    cloud_.origin = {712000, 4934000, 182};
    cloud_.crs = "EPSG:32614";
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j < 100; ++j) {
        const float x = 0.01f * i, y = 0.01f * j;
        cloud_.xyz.emplace_back(x + 0.123f, y + 0.456f, 0.5f + 0.1f * std::sin(6 * x) * std::cos(5 * y));
      }
    cloud_.scalars["classification"].assign(cloud_.size(), 5);
    las_ = Path("plot.las");
    ASSERT_TRUE(traits::WriteCloud(las_, cloud_));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
  traits::Cloud cloud_;
  std::string las_;
};

TEST_F(FieldCli, APlotsLasGoesToPlyAndBackWithItsMillimetres) {
  const Output to_ply = Shell(kCli + " filter voxel " + las_ + " " + Path("plot.ply") + " --size 0.001");
  ASSERT_EQ(to_ply.status, 0) << to_ply.text;
  const Output back = Shell(kCli + " filter voxel " + Path("plot.ply") + " " + Path("back.las") + " --size 0.001");
  ASSERT_EQ(back.status, 0) << back.text;
  auto a = traits::ReadCloud(las_), b = traits::ReadCloud(Path("back.las"));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size()) << "a 1 mm voxel keeps every point of a 1 cm grid";
  EXPECT_EQ(b->crs, "EPSG:32614") << "the CRS travels with the cloud";
  // Voxel centroids may come in another order: compare the sorted world coordinates, exactly
  // on LAS's 1 mm grid (a float of UTM would be off by up to 0.25 m).
  auto sorted = [](const traits::Cloud& c) {
    std::vector<std::array<long long, 3>> v;
    for (size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d p = c.World(i) * 1000;
      v.push_back({std::llround(p.x()), std::llround(p.y()), std::llround(p.z())});
    }
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(*a), sorted(*b));
  EXPECT_EQ(b->scalars.at("classification")[0], 5);
}

TEST_F(FieldCli, RoughnessReportsCanopyRoughnessAndLabelsEachPoint) {
  const Output r = Shell("(" + kCli + " roughness " + las_ + " --out " + Path("rough.ply") + " 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  for (const char* key : {"canopy_roughness", "point_roughness_median_m", "point_roughness_iqr_m", "radius_m", "points"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["points"], 20000);
  EXPECT_EQ(j["points_without_plane"], 0);
  // A smooth wave sampled without noise: a point's distance to the plane of its neighbours
  // comes from curvature alone. At curvature k a point sits k r^2 / 4 off the plane of a disc
  // of radius r about it; here k <= 0.1 (6^2 + 5^2) = 6.1 /m at r = 0.1 m: under 15 mm, and
  // nowhere zero.
  EXPECT_GT(j["point_roughness_median_m"].get<double>(), 0);
  EXPECT_LT(j["point_roughness_q3_m"].get<double>(), 0.015);
  const double cr = std::pow(j["point_roughness_iqr_m"].get<double>(), j["point_roughness_median_m"].get<double>());
  EXPECT_NEAR(j["canopy_roughness"].get<double>(), cr, 1e-12);
  auto labelled = traits::ReadCloud(Path("rough.ply"));
  ASSERT_TRUE(labelled) << labelled.error().message;
  ASSERT_TRUE(labelled->scalars.count("point_roughness"));
  EXPECT_GT(labelled->origin.y(), 4.9e6) << "the labelled cloud keeps its field coordinates";

  const Output csv = Shell("(" + kCli + " roughness " + las_ + " --format csv 2>/dev/null)");
  ASSERT_EQ(csv.status, 0);
  EXPECT_EQ(csv.text.rfind("cloud,radius_m,points,points_without_plane,canopy_roughness,", 0), 0u) << csv.text;
}

TEST_F(FieldCli, GroundClassifiesTheSoilAndMeasuresHeightsAboveIt) {
  // Soil on a 10 % slope every 5 cm over 4 x 2 m, and a 0.3 m box of leaves (its top and
  // bottom) standing 0.2 m above it; in UTM.
  traits::Cloud plot;
  plot.origin = {712000, 4934000, 180};
  std::vector<bool> soil;
  size_t soil_points = 0;
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 40; ++j) {
      const float x = 0.05f * i, y = 0.05f * j;
      if (x > 1.84f && x < 2.16f && y > 0.84f && y < 1.16f) continue;  // hidden under the cube, as from above
      plot.xyz.emplace_back(x, y, 0.1f * x);
      soil.push_back(true);
      ++soil_points;
    }
  for (int a = 0; a <= 30; ++a)
    for (int b = 0; b <= 30; ++b)
      for (int face = 0; face < 2; ++face) {
        const float u = 0.01f * a, v = 0.01f * b;
        plot.xyz.emplace_back(1.85f + u, 0.85f + v, 0.1f * 2.0f + 0.2f + 0.3f * face);  // top and bottom
        soil.push_back(false);
      }
  const std::string in = Path("slope.las");
  ASSERT_TRUE(traits::WriteCloud(in, plot));
  const Output r = Shell("(" + kCli + " ground " + in + " --out " + Path("ground.las") + " --model " + Path("model.csv") +
                         " --resolution 0.2 --class-threshold 0.05 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_EQ(j["ground_points"], soil_points) << "every soil point, and no leaf";
  auto out = traits::ReadCloud(Path("ground.las"));
  ASSERT_TRUE(out) << out.error().message;
  ASSERT_EQ(out->size(), plot.size());
  size_t right = 0;
  for (size_t i = 0; i < out->size(); ++i) right += (out->scalars.at("classification")[i] == 2) == soil[i];
  EXPECT_EQ(right, plot.size());
  auto model = traits::ReadCloud(Path("model.csv"));
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_GT(model->size(), 200u);
  // Under the cube (no soil seen there) the model spans the slope: 0.2 m at x = 2 m.
  double nearest = 1e9, z = 0;
  for (size_t i = 0; i < model->size(); ++i) {
    const Eigen::Vector3d p = model->World(i);
    const double d = std::hypot(p.x() - 712002.0, p.y() - 4934001.0);
    if (d < nearest) nearest = d, z = p.z();
  }
  EXPECT_NEAR(z, 180.2, 0.02);
  // HCSF needs colours, and this cloud has none: said in one line.
  const Output hue = Shell(kCli + " ground " + in + " --out " + Path("hue.las") + " --hue");
  EXPECT_NE(hue.status, 0);
  EXPECT_NE(hue.text.find("slope.las: the cloud has no colours: HCSF needs the hue"), std::string::npos) << hue.text;
}

TEST_F(FieldCli, BadLasIsNamedInOneLine) {
  std::ifstream in(las_, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(Path("cut.las"), std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  const Output cut = Shell(kCli + " roughness " + Path("cut.las"));
  EXPECT_NE(cut.status, 0);
  EXPECT_NE(cut.text.find(Path("cut.las") + ": the header promises 20000 points of 20 bytes, but only 19995 whole records"),
            std::string::npos) << cut.text;
  EXPECT_EQ(std::count(cut.text.begin(), cut.text.end(), '\n'), 1) << cut.text;
  bytes[104] = static_cast<char>(0x80);
  std::ofstream(Path("plot.laz"), std::ios::binary) << bytes;
  const Output laz = Shell(kCli + " roughness " + Path("plot.laz"));
  EXPECT_NE(laz.status, 0);
  EXPECT_NE(laz.text.find("LAZ (compressed LAS) is not read here: decompress it to LAS first"), std::string::npos) << laz.text;
}

}  // namespace
