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
  r = Shell(kCli + " organs evaluate " + (dir_ / "plant.ply").string() + " " + (dir_ / "mesh.ply").string() + " 2>&1");
  EXPECT_EQ(r.status, 1) << "the prediction has organ codes, but the mesh holds no per-vertex labels";
  EXPECT_NE(r.text.find("mesh.ply"), std::string::npos) << r.text;
}

}  // namespace
