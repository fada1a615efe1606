// `phenorig traits` as a user runs it: JSON with every key and the settings used, CSV, errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";

class TraitsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() / ("phenorig-traits-" + std::to_string(getpid()) + ".ply");
    phenorig::traits::Cloud c;  // a 0.2 x 0.1 x 0.3 m solid box on a 1 cm grid
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; j <= 10; ++j)
        for (int k = 0; k <= 30; ++k) c.xyz.emplace_back(i * 0.01f, j * 0.01f, k * 0.01f);
    ASSERT_TRUE(phenorig::traits::WritePly(path_, c));
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_;
};

TEST_F(TraitsCli, JsonHasEveryKeyInSiUnitsAndTheSettings) {
  const Output r = Shell(kCli + " traits " + path_ + " --set voxel_size_m=0.01");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  for (const char* key : {"plant_height_m", "plant_length_m", "plant_width_m", "centroid_height_m", "centroid_height_ratio",
                          "obb_length_m", "obb_width_m", "obb_height_m", "top_convex_hull_area_m2",
                          "side_convex_hull_area_m2", "top_concave_hull_area_m2", "side_concave_hull_area_m2",
                          "convex_hull_volume_m3", "convex_hull_area_m2", "layered_convex_hull_volume_m3",
                          "layered_convex_hull_area_m2", "voxel_volume_m3", "voxel_area_m2",
                          "voxel_area_ratio_top_bottom", "obb_volume_m3", "obb_area_m2", "alpha_shape_volume_m3",
                          "alpha_shape_area_m2", "upper_lower_volume_ratio"})
    EXPECT_TRUE(j.contains(key) && j[key].is_number()) << key;
  EXPECT_NEAR(j["plant_height_m"].get<double>(), 0.30, 1e-6);
  EXPECT_NEAR(j["convex_hull_volume_m3"].get<double>(), 0.2 * 0.1 * 0.3, 1e-6);
  EXPECT_EQ(j["parameters"]["voxel_size_m"], 0.01);
  EXPECT_EQ(j["parameters"]["alpha_m"], 0.02);
  EXPECT_EQ(j["points"], 21 * 11 * 31);
}

TEST_F(TraitsCli, CsvIsAHeaderAndARow) {
  const Output r = Shell(kCli + " traits " + path_ + " --format csv");
  ASSERT_EQ(r.status, 0) << r.text;
  ASSERT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 2) << r.text;
  EXPECT_EQ(r.text.rfind("input,points,plant_height_m,", 0), 0u) << r.text;
}

TEST_F(TraitsCli, BadInputIsOneLineWithAnExitCode) {
  Output r = Shell(kCli + " traits /nonexistent.ply");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.text, "phenorig traits: /nonexistent.ply: no such file\n");
  r = Shell(kCli + " traits " + path_ + " --set alpha_m=big");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("expected name=number"), std::string::npos) << r.text;
  r = Shell(kCli + " traits " + path_ + " --set voxel_size_m=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("voxel_size_m must be a length"), std::string::npos) << r.text;
  r = Shell(kCli + " traits --help");
  EXPECT_NE(r.text.find("layered_convex_hull_volume_m3 [m3]: "), std::string::npos) << "definitions in --help";
}

// --bootstrap: each parameter's uncertainty from the cloud drawn again and again with its scale
// error and its noise, the errors taken from the reconstruction's report where given.
TEST_F(TraitsCli, TheBootstrapGivesEachParameterItsUncertaintyFromTheReconstructionsErrors) {
  const std::string dir = path_ + ".d";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/recon.json") << R"({"scale": {"disagreement": -0.01}, "carving": {"voxel_m": 0.002}})";
  // Scale only (--point-sd-m 0): a 1 % scale error spreads the 0.3 m height by 3 mm. 40 draws
  // give the SD to 1/sqrt(78) = 11 %; 35 % is three times that.
  Output r = Shell(kCli + " traits " + path_ + " --bootstrap 40 --recon " + dir + "/recon.json --point-sd-m 0 --out " + dir + "/t.json");
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("bootstrap of 40 draws"), std::string::npos) << "progress on standard error: " << r.text;
  std::ifstream in(dir + "/t.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["uncertainty_method"]["method"], "parametric bootstrap");
  EXPECT_DOUBLE_EQ(j["uncertainty_method"]["scale_sd"].get<double>(), 0.01) << "the disagreement's size";
  EXPECT_NEAR(j["uncertainty"]["plant_height_m"].get<double>(), 0.003, 0.35 * 0.003);
  EXPECT_NEAR(j["uncertainty"]["convex_hull_volume_m3"].get<double>(), 0.03 * 0.006, 0.35 * 0.03 * 0.006) << "3 x the scale's";
  for (const auto& [key, unit] : j["units"].items())
    if (j[key].is_number()) EXPECT_TRUE(j["uncertainty"].contains(key)) << key;
  // A surface without noise (a 1 cm grid on the box's top face): the voxel's quantisation
  // (2 mm / sqrt 12) stands in for the noise it does not show.
  phenorig::traits::Cloud top;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 10; ++j) top.xyz.emplace_back(i * 0.01f, j * 0.01f, 0.3f);
  ASSERT_TRUE(phenorig::traits::WritePly(dir + "/top.ply", top));
  r = Shell(kCli + " traits " + dir + "/top.ply --bootstrap 5 --recon " + dir + "/recon.json --format csv --out " + dir + "/t.csv");
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("point sd 0.57735 mm"), std::string::npos) << r.text;
  std::ifstream csv(dir + "/t.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",plant_height_m_sd,"), std::string::npos) << header;
  // A report that is not there, or not one: one line naming it.
  r = Shell(kCli + " traits " + path_ + " --bootstrap 5 --recon " + dir + "/none.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.text, "phenorig traits: --bootstrap: " + dir + "/none.json: cannot be read\n");
  std::ofstream(dir + "/bad.json") << "{scale";
  r = Shell(kCli + " traits " + path_ + " --bootstrap 5 --recon " + dir + "/bad.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("bad.json: not a reconstruction report"), std::string::npos) << r.text;
  std::filesystem::remove_all(dir);
}

TEST_F(TraitsCli, FilterAndClusterCommandsWriteClouds) {
  const std::string out = path_ + ".out.ply";
  Output r = Shell(kCli + " filter sor " + path_ + " " + out + " --k 20 --std-ratio 2.0");
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("sor: kept "), std::string::npos) << r.text;
  r = Shell(kCli + " cluster dbscan " + path_ + " " + out + " --eps 0.015 --min-points 5");
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("dbscan (eps 0.015000 m): 1 clusters, 0 noise points"), std::string::npos) << r.text;
  auto labelled = phenorig::traits::ReadCloud(out);
  ASSERT_TRUE(labelled);
  EXPECT_EQ(labelled->scalars.at("label").size(), labelled->size());
  r = Shell(kCli + " filter voxel " + path_ + " " + out + " --size 0.02");
  EXPECT_NE(r.text.find("voxel: kept "), std::string::npos) << r.text;
  r = Shell(kCli + " filter crop " + path_ + " " + out + " --box 0,0,0,1,1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("--box takes 6 comma-separated numbers"), std::string::npos) << r.text;
  r = Shell(kCli + " filter colour " + path_ + " " + out + " --space hsv --min 0,0,0 --max 1,1,1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("the cloud has no colour"), std::string::npos) << r.text;
  std::filesystem::remove(out);
}

TEST(SoybeanPreset, SceneWithPotTableAndReferenceMeasuresLikeThePlant) {
  // plant-synth's whole scene (pot, table, red reference sphere, 0.5 mm noise) through the preset
  // must measure like the plant alone. SOR trims real leaf tips too (about 1 % of the points at
  // this density), which shortens extents by a few millimetres and hull volumes by a few percent:
  // 8 mm and 8 %. A pot, table or sphere left in would add centimetres and double the hull.
  const std::string dir = std::filesystem::temp_directory_path() / ("phenorig-preset-" + std::to_string(getpid()));
  Output r = Shell(std::string(PHENORIG_BIN_DIR) + "/plant-synth --species soybean --stage V5 --seed 3 --noise 0.0005 "
                   "--density 1000000 --out " + dir);
  ASSERT_EQ(r.status, 0) << r.text;
  r = Shell(kCli + " traits " + dir + "/scene.ply --preset soybean 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  std::ifstream truth_file(dir + "/ground_truth.json");
  const auto truth = nlohmann::json::parse(truth_file);
  for (const char* key : {"plant_height_m", "plant_length_m", "plant_width_m"})
    EXPECT_NEAR(j[key].get<double>(), truth[key].get<double>(), 0.008) << key;
  EXPECT_NEAR(j["convex_hull_volume_m3"].get<double>(), truth["convex_hull_volume_m3"].get<double>(),
              truth["convex_hull_volume_m3"].get<double>() * 0.08);
  EXPECT_EQ(j["preprocessing"].size(), 4u);
  EXPECT_EQ(j["parameters"]["preset"], "soybean");
  std::filesystem::remove_all(dir);
}

TEST(PlatformCli, SubPlotsOfAPlantEyeStyleFile) {
  // Two trays of soil with a leaf layer each, written with PlantEye's extra fields.
  phenorig::traits::Cloud c;
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < 50; ++i)
      for (int j = 0; j < 50; ++j) c.xyz.emplace_back(0.7f * t + i * 0.01f, j * 0.01f, 0.f);
    for (int i = 0; i < 150; ++i)
      for (int j = 0; j < 150; ++j) c.xyz.emplace_back(0.7f * t + 0.1f + i * 0.002f, 0.1f + j * 0.002f, 0.15f + 0.1f * t);
  }
  c.scalars["intensity"] = std::vector<float>(c.size(), 1000.f);
  c.scalars["xpos"] = std::vector<float>(c.size(), 0.f);
  c.scalars["profile"] = std::vector<float>(c.size(), 3.f);
  const std::string path = std::filesystem::temp_directory_path() / ("phenorig-platform-" + std::to_string(getpid()) + ".ply");
  ASSERT_TRUE(phenorig::traits::WritePly(path, c));
  const Output r = Shell(kCli + " platform " + path);
  std::filesystem::remove(path);
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  ASSERT_EQ(j["subplots"].size(), 2u);
  EXPECT_NEAR(j["subplots"][0]["plant_height_m"].get<double>(), 0.15, 1e-6);
  EXPECT_NEAR(j["subplots"][1]["plant_height_m"].get<double>(), 0.25, 1e-6);
  EXPECT_NEAR(j["subplots"][1]["total_leaf_area_m2"].get<double>(), 0.09, 0.001);
  EXPECT_EQ(j["parameters"]["top_fraction"], 0.1);
}

}  // namespace

// The image commands run in phenorig-imaging, exec'd from phenorig's folder with the arguments
// and exit status unchanged; without it, one line says which program is missing and where.
TEST(PhenorigDispatch, ImageCommandsRunInTheImagingProgramAndItsAbsenceIsNamed) {
  const Output help = Shell(kCli + " recon --help");
  ASSERT_EQ(help.status, 0) << help.text;
  EXPECT_NE(help.text.find("Usage: phenorig recon"), std::string::npos) << help.text;
  EXPECT_NE(help.text.find("--scan"), std::string::npos) << help.text;
  const Output bad = Shell(kCli + " recon --scan /nonexistent-scan-folder");
  EXPECT_NE(bad.status, 0) << bad.text;
  EXPECT_NE(bad.text.find("/nonexistent-scan-folder"), std::string::npos) << bad.text;

  const auto alone = std::filesystem::temp_directory_path() / ("phenorig-alone-" + std::to_string(getpid()));
  std::filesystem::create_directories(alone);
  std::filesystem::copy_file(kCli, alone / "phenorig", std::filesystem::copy_options::overwrite_existing);
  const Output missing = Shell((alone / "phenorig").string() + " calibrate --help");
  EXPECT_EQ(missing.status, 127) << missing.text;
  EXPECT_NE(missing.text.find((alone / "phenorig-imaging").string()), std::string::npos) << missing.text;
  EXPECT_EQ(std::count(missing.text.begin(), missing.text.end(), '\n'), 1) << missing.text;
  // The trait commands need nothing beside the program.
  EXPECT_EQ(Shell((alone / "phenorig").string() + " traits --help").status, 0);
  std::filesystem::remove_all(alone);
}
