// `phenorig organs` as a user runs it on a plant-synth plant: organs.ply with integer organ and
// instance fields, organs.json with its fixed keys, `organs evaluate` against the plant's own
// labels, and one clear line for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";
const std::string kSynth = PHENORIG_BIN_DIR "/plant-synth";

class OrgansCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("phenorig-organs-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    const Output r = Shell(kSynth + " --species wheat --stage V3 --seed 3 --density 500000 --no-reference --out " + dir_.string());
    ASSERT_EQ(r.status, 0) << r.text;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(OrgansCli, WritesTheLabelledCloudAndEveryKey) {
  const std::string out = (dir_ / "organs").string();
  const Output r = Shell("(" + kCli + " organs " + (dir_ / "plant.ply").string() + " --species wheat --out " + out + " 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  for (const char* key : {"leaf_count", "tiller_count", "stem_height_m", "plant_height_pulled_m", "cotyledon_node_height_m", "haun_stage"})
    EXPECT_TRUE(j["plant"].contains(key)) << key;
  EXPECT_EQ(j["plant"]["leaf_count"], 3) << "three leaves on the main stem at V3";
  ASSERT_EQ(j["leaves"].size(), 3u);
  for (const char* key : {"instance", "rank", "length_m", "width_m", "area_m2", "mesh_area_m2", "angle_deg", "insertion_height_m",
                          "azimuth_deg", "base", "tip", "midrib"})
    EXPECT_TRUE(j["leaves"][0].contains(key)) << key;
  for (const char* key : {"instance", "kind", "height_m", "base_diameter_m"}) EXPECT_TRUE(j["stems"][0].contains(key)) << key;
  EXPECT_EQ(j["stems"][0]["kind"], "main");
  EXPECT_EQ(j["parameters"]["slice_m"]["unit"], "m");
  // The same JSON on disk, and a PLY whose organ and instance are integers, read back.
  std::ifstream on_disk(out + "/organs.json");
  EXPECT_EQ(nlohmann::json::parse(on_disk)["plant"], j["plant"]);
  std::ifstream ply(out + "/organs.ply", std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(ply)), {});
  header = header.substr(0, header.find("end_header"));
  EXPECT_NE(header.find("property int organ"), std::string::npos) << header;
  EXPECT_NE(header.find("property int instance"), std::string::npos) << header;
  auto cloud = phenorig::traits::ReadCloud(out + "/organs.ply");
  ASSERT_TRUE(cloud) << cloud.error().message;
  size_t leaf_points = 0;
  for (float v : cloud->scalars.at("organ")) leaf_points += v == 4.0f;
  EXPECT_GT(leaf_points, cloud->size() / 2) << "a wheat plant is mostly leaf";
}

// The bootstrap segments each draw afresh. A 1 % scale error alone leaves this V3 plant's three
// leaves three (the count's SD 0) and spreads its pulled height, a length, by 1 % of it: over 8
// draws the sample SD lies within 0.41-1.6 of the true one 95 % of the time (chi-square, 7
// degrees of freedom). Each leaf is found in every draw, and its length spreads by at least
// that much. Not by at most: the segmentation itself moves with the scale, since its cells do not
// (the top leaf's length spreads by 13 %, its angle by 6 degrees: what this figure is for).
// Points moved by 5 cm make the plant unrecognisable: its count spreads, and its leaves are not
// found again in every draw.
TEST_F(OrgansCli, TheBootstrapGivesThePlantsTraitsTheirSpreadOverDrawsSegmentedAfresh) {
  const std::string out = (dir_ / "bootstrap").string(), cloud = (dir_ / "plant.ply").string();
  const Output r = Shell("(" + kCli + " organs " + cloud + " --species wheat --bootstrap 8 --scale-sd 0.01 --point-sd-m 0 --out " + out +
                         " 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  ASSERT_TRUE(j.contains("uncertainty") && j["uncertainty"].contains("plant")) << r.text.substr(0, 300);
  const auto& sd = j["uncertainty"]["plant"];
  for (const auto& [key, value] : j["plant"].items()) EXPECT_TRUE(sd.contains(key)) << key;
  EXPECT_EQ(sd["leaf_count"], 0.0);
  const double pulled = j["plant"]["plant_height_pulled_m"].get<double>();
  EXPECT_GT(sd["plant_height_pulled_m"].get<double>(), 0.41 * 0.01 * pulled);
  EXPECT_LT(sd["plant_height_pulled_m"].get<double>(), 1.6 * 0.01 * pulled);
  EXPECT_EQ(j["uncertainty_method"]["draws"], 8);
  ASSERT_EQ(j["uncertainty"]["leaves"].size(), j["leaves"].size());
  for (size_t i = 0; i < j["leaves"].size(); ++i) {
    const auto& leaf = j["leaves"][i];
    const auto& spread = j["uncertainty"]["leaves"][i];
    EXPECT_EQ(spread["instance"], leaf["instance"]);
    EXPECT_EQ(spread["draws_matched"], 8) << "leaf " << leaf["instance"];
    const double length = leaf["length_m"].get<double>();
    EXPECT_GT(spread["length_m"].get<double>(), 0.41 * 0.01 * length) << "leaf " << leaf["instance"];
    EXPECT_TRUE(spread["angle_deg"].is_number()) << "leaf " << leaf["instance"];
    EXPECT_FALSE(spread.contains("base")) << "a point has no SD of its own";
  }
  const Output wild = Shell("(" + kCli + " organs " + cloud + " --species wheat --bootstrap 5 --point-sd-m 0.05 --out " + out + " 2>/dev/null)");
  ASSERT_EQ(wild.status, 0) << wild.text;
  const auto w = nlohmann::json::parse(wild.text);
  EXPECT_GT(w["uncertainty"]["plant"]["leaf_count"].get<double>(), 0.5);
  int found_every_time = 0;
  for (const auto& spread : w["uncertainty"]["leaves"]) found_every_time += spread["draws_matched"].get<int>() == 5;
  EXPECT_LT(found_every_time, static_cast<int>(w["leaves"].size())) << w["uncertainty"].dump();
  const Output bad = Shell(kCli + " organs " + cloud + " --bootstrap 5 --recon " + (dir_ / "no-recon.json").string() + " --out " + out + " 2>&1");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.text.find("no-recon.json: cannot be read"), std::string::npos) << bad.text;
}

TEST_F(OrgansCli, EvaluateScoresTheSegmentationAgainstTheTruth) {
  const std::string out = (dir_ / "organs").string();
  ASSERT_EQ(Shell(kCli + " organs " + (dir_ / "plant.ply").string() + " --species wheat --out " + out + " > /dev/null 2>&1").status, 0);
  const Output r = Shell(kCli + " organs evaluate " + out + " " + (dir_ / "plant.ply").string());
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_EQ(j["instances"]["truth"], 3);
  EXPECT_EQ(j["instances"]["matched"], 3) << r.text;
  EXPECT_DOUBLE_EQ(j["instances"]["f_score"].get<double>(), 1.0);
  EXPECT_GT(j["semantic_iou"]["leaf"].get<double>(), 0.9);
  // ground_truth.json beside the truth gives the leaves' errors: wheat leaves of 10-14 cm, today
  // within 1 cm (the goal is 3 mm).
  ASSERT_TRUE(j.contains("leaf_errors")) << r.text;
  EXPECT_EQ(j["leaf_errors"]["leaves_compared"], 3);
  EXPECT_LT(j["leaf_errors"]["length_rmse_m"].get<double>(), 0.01);
  EXPECT_EQ(j["plant"]["leaf_count"]["predicted"], j["plant"]["leaf_count"]["truth"]);
}

TEST_F(OrgansCli, BadInputGetsOneLine) {
  Output r = Shell(kCli + " organs " + (dir_ / "missing.ply").string() + " 2>&1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("missing.ply"), std::string::npos) << r.text;
  r = Shell(kCli + " organs " + (dir_ / "plant.ply").string() + " --set slices=3 2>&1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("unknown organ setting 'slices'"), std::string::npos) << r.text;
  // A mesh with neither colours nor labels cannot be truth.
  const std::string bare = (dir_ / "bare.ply").string();
  std::ofstream(bare) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  r = Shell(kCli + " organs evaluate " + (dir_ / "plant.ply").string() + " " + bare + " 2>&1");
  EXPECT_EQ(r.status, 1) << r.text;
  EXPECT_NE(r.text.find("bare.ply: a mesh with no labels"), std::string::npos) << r.text;
}

// The plant's mesh as a labelling tool would leave it: one colour per organ on its faces, no
// class. The segmentation is scored on instances alone: the wheat plant's stem and three leaves
// are four organs, each found (F = 1, as against the labelled cloud above).
TEST_F(OrgansCli, EvaluateAgainstAMeshWithOneColourPerOrgan) {
  auto mesh = phenorig::traits::ReadPlyMesh((dir_ / "mesh.ply").string());
  ASSERT_TRUE(mesh) << mesh.error().message;
  const std::string coloured = (dir_ / "coloured.ply").string();
  {
    std::ofstream out(coloured);
    out << "ply\nformat ascii 1.0\nelement vertex " << mesh->vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << mesh->faces.triangles.size()
        << "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    for (const auto& p : mesh->vertices.xyz) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    const auto& organ = mesh->faces.scalars.at("organ");
    const auto& instance = mesh->faces.scalars.at("instance");
    for (size_t t = 0; t < mesh->faces.triangles.size(); ++t) {
      const auto& v = mesh->faces.triangles[t];
      out << "3 " << v[0] << ' ' << v[1] << ' ' << v[2] << ' ' << static_cast<int>(organ[t]) * 50 << ' '
          << static_cast<int>(instance[t]) * 40 + 20 << " 90\n";
    }
  }
  const std::string out = (dir_ / "organs").string();
  ASSERT_EQ(Shell(kCli + " organs " + (dir_ / "plant.ply").string() + " --species wheat --out " + out + " > /dev/null 2>&1").status, 0);
  const Output r = Shell(kCli + " organs evaluate " + out + " " + coloured + " 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_TRUE(j["instances_only"].get<bool>());
  EXPECT_EQ(j["truth_source"], "mesh, 4 face colours (one per organ)");
  EXPECT_EQ(j["instances"]["truth"], 4) << r.text;
  EXPECT_EQ(j["instances"]["matched"], 4) << r.text;
  EXPECT_EQ(j["points_unmatched"], 0) << "the mesh sampled every millimetre has a point within 5 mm of each predicted one";
}

// The octree baseline through the same command: organs.json with its keys, method named. On an
// evenly sampled plant whose leaves meet the stem it finds one organ (its known weakness, which
// the benchmark reports), and says so.
TEST_F(OrgansCli, TheOctreeBaselineIsSelectable) {
  const std::string out = (dir_ / "octree").string();
  const Output r =
      Shell("(" + kCli + " organs " + (dir_ / "plant.ply").string() + " --species wheat --method octree --out " + out + " 2>&1 >/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  std::ifstream in(out + "/organs.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["method"], "octree");
  EXPECT_TRUE(j["plant"].contains("leaf_count"));
  EXPECT_LE(j["plant"]["leaf_count"].get<int>(), 1);
  EXPECT_NE(r.text.find("note:"), std::string::npos) << r.text;
}

}  // namespace
