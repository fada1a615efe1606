// `phenorig plants-in-plot` and its `evaluate` as a user runs them on a plant-synth field: two
// rows of five cotton plants 20 cm apart on sloped soil in UTM coordinates. The labelled PLY's
// integer fields, the table's keys, the plants where plant-synth put them; evaluate's keys for
// ours and each baseline; and bad input refused in one line that names the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";
const std::string kSynth = PHENORIG_BIN_DIR "/plant-synth";

class PlantsInPlotCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (std::filesystem::temp_directory_path() / ("phenorig-plants-" + std::to_string(getpid()))).string();
    std::filesystem::remove_all(dir_);
    const Output synth = Shell(kSynth + " field --rows 2 --plants-per-row 5 --plant-spacing 0.2 --seed 4 --out " + dir_);
    ASSERT_EQ(synth.status, 0) << synth.text;
    segmented_ = Shell(kCli + " plants-in-plot " + dir_ + "/field.ply --out " + dir_ + "/out");
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static std::string dir_;
  static Output segmented_;
};
std::string PlantsInPlotCli::dir_;
Output PlantsInPlotCli::segmented_;

TEST_F(PlantsInPlotCli, WritesALabelledCloudAndOneRowPerPlantWhereItStands) {
  ASSERT_EQ(segmented_.status, 0) << segmented_.text;
  EXPECT_NE(segmented_.text.find("instances: 10 plants"), std::string::npos) << segmented_.text;
  std::ifstream csv(dir_ + "/out/plants.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "instance,x,y,height_m,cotyledon_node_height_m,leaf_count,leaf_area_m2,row,points");
  std::ifstream json_file(dir_ + "/out/plants.json");
  const auto j = nlohmann::json::parse(json_file);
  ASSERT_EQ(j["plants"].size(), 10u);
  std::ifstream truth_file(dir_ + "/truth.json");
  const auto truth = nlohmann::json::parse(truth_file);
  for (const auto& p : j["plants"]) {
    for (const char* key : {"instance", "x", "y", "height_m", "cotyledon_node_height_m", "leaf_count", "leaf_area_m2"})
      EXPECT_TRUE(p.contains(key)) << key;
    // Each plant where plant-synth planted one, in the map's UTM coordinates (metres, 1 cm: the
    // stem's radius and bow); instances numbered row by row along the rows.
    double nearest = 1e9;
    for (const auto& t : truth["plants"])
      nearest = std::min(nearest, std::hypot(p["x"].get<double>() - t["x"].get<double>(), p["y"].get<double>() - t["y"].get<double>()));
    EXPECT_LT(nearest, 0.01) << p.dump();
  }
  EXPECT_EQ(j["plants"][0]["row"], 0);
  EXPECT_EQ(j["plants"][9]["row"], 1);
  EXPECT_LT(j["plants"][0]["x"].get<double>(), j["plants"][4]["x"].get<double>()) << "along the row";
  EXPECT_EQ(j["parameters"]["rows_along"], "x");
  EXPECT_EQ(j["parameters"]["method"], "attachment");
  std::ifstream ply(dir_ + "/out/plants.ply", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(ply)), {});
  text = text.substr(0, text.find("end_header"));
  EXPECT_NE(text.find("property int instance"), std::string::npos) << text;
  EXPECT_NE(text.find("property int ground"), std::string::npos) << text;
  EXPECT_NE(text.find("property double x"), std::string::npos) << "world coordinates, exact: " << text;
  EXPECT_NE(text.find("property int outlier"), std::string::npos) << text;
  EXPECT_EQ(j["parameters"]["outlier_neighbours"], 20);
}

// Strays the outlier step takes stay in plants.ply, in their place, marked outlier 1, in no
// plant and not ground; with --outlier-neighbours 0 none is marked.
TEST_F(PlantsInPlotCli, OutliersStayInTheLabelledCloudMarked) {
  const std::string noisy = dir_ + "/noisy";
  ASSERT_EQ(Shell(kSynth + " field --rows 1 --plants-per-row 3 --plant-spacing 0.2 --seed 4 --outliers 0.02 --out " + noisy).status, 0);
  const Output run = Shell(kCli + " plants-in-plot " + noisy + "/field.ply --out " + noisy + "/out");
  ASSERT_EQ(run.status, 0) << run.text;
  EXPECT_NE(run.text.find("instances: 3 plants"), std::string::npos) << run.text;
  auto in = phenorig::traits::ReadCloud(noisy + "/field.ply");
  auto out = phenorig::traits::ReadCloud(noisy + "/out/plants.ply");
  ASSERT_TRUE(in && out);
  ASSERT_EQ(out->size(), in->size()) << "every input point, in its order";
  const auto& outlier = out->scalars.at("outlier");
  const auto& cls = in->scalars.at("classification");
  size_t strays = 0, taken = 0;
  for (size_t i = 0; i < in->size(); ++i) {
    strays += cls[i] == 7;
    if (outlier[i] > 0.5f) {
      taken += cls[i] == 7;
      EXPECT_EQ(out->scalars.at("instance")[i], -1);
      EXPECT_EQ(out->scalars.at("ground")[i], 0);
    }
  }
  EXPECT_GE(taken, strays * 8 / 10) << "of " << strays;
  ASSERT_EQ(Shell(kCli + " plants-in-plot " + noisy + "/field.ply --outlier-neighbours 0 --out " + noisy + "/all").status, 0);
  auto all = phenorig::traits::ReadCloud(noisy + "/all/plants.ply");
  ASSERT_TRUE(all);
  const auto& none = all->scalars.at("outlier");
  EXPECT_EQ(std::count(none.begin(), none.end(), 1.0f), 0);
}

TEST_F(PlantsInPlotCli, EvaluateReportsOursAndEachBaselineWithTheSameKeys) {
  ASSERT_EQ(segmented_.status, 0) << segmented_.text;
  const Output r = Shell("(" + kCli + " plants-in-plot evaluate " + dir_ + "/out/plants.ply " + dir_ + "/field.ply 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  const char* keys[] = {"truth", "predicted", "tp", "fp", "fn", "precision", "recall", "f_score", "iou"};
  for (const char* key : keys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["truth"], 10);
  EXPECT_EQ(j["predicted"], 10);
  // At 20 cm the canopies still touch; measured IoU 0.94 on this kind of field.
  EXPECT_GE(j["iou"].get<double>(), 0.85);
  for (const char* baseline : {"dbscan", "euclidean", "hdbscan"}) {
    ASSERT_TRUE(j["baselines"].contains(baseline)) << baseline;
    for (const char* key : keys) EXPECT_TRUE(j["baselines"][baseline].contains(key)) << baseline << " " << key;
    EXPECT_LT(j["baselines"][baseline]["iou"].get<double>(), j["iou"].get<double>()) << baseline;
  }
  EXPECT_GT(j["surface_density_per_m2"].get<double>(), 0);
  const Output csv = Shell("(" + kCli + " plants-in-plot evaluate " + dir_ + "/out/plants.ply " + dir_ + "/field.ply --format csv 2>/dev/null)");
  ASSERT_EQ(csv.status, 0) << csv.text;
  std::istringstream lines(csv.text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "method,truth,predicted,tp,fp,fn,precision,recall,f_score,iou");
  int methods = 0;
  while (std::getline(lines, line)) ++methods;
  EXPECT_EQ(methods, 4) << csv.text;
}

TEST_F(PlantsInPlotCli, ALasFieldGivesTheSamePlants) {
  const Output r = Shell(kCli + " plants-in-plot " + dir_ + "/field.las --out " + dir_ + "/las");
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_NE(r.text.find("instances: 10 plants"), std::string::npos) << r.text;
}

TEST_F(PlantsInPlotCli, PlotsCountsThePlantsOfEachPlotOfItsMap) {
  const std::string two = dir_ + "/two";
  ASSERT_EQ(Shell(kSynth + " field --plots 2 --rows 1 --plants-per-row 4 --plant-spacing 0.2 --seed 6 --out " + two).status, 0);
  const Output r = Shell("(" + kCli + " plots " + two + "/field.las --plots " + two + "/plots.geojson --count-plants 2>/dev/null)");
  ASSERT_EQ(r.status, 0) << r.text;
  std::istringstream lines(r.text);
  std::string header, line;
  std::getline(lines, header);
  const auto columns = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::string> names = columns(header);
  const size_t at = std::find(names.begin(), names.end(), "plant_count") - names.begin();
  ASSERT_LT(at, names.size()) << header;
  int plots = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(columns(line).at(at), "4") << line;
    ++plots;
  }
  EXPECT_EQ(plots, 2);
}

TEST_F(PlantsInPlotCli, BadInputIsRefusedInOneLineNamingIt) {
  // Clouds of other points.
  const std::string other = dir_ + "/other";
  ASSERT_EQ(Shell(kSynth + " field --rows 1 --plants-per-row 2 --out " + other).status, 0);
  Output r = Shell(kCli + " plants-in-plot evaluate " + dir_ + "/out/plants.ply " + other + "/field.ply");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.text.find("both must hold the same points"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find(other + "/field.ply"), std::string::npos) << r.text;
  // A truth without instances.
  phenorig::traits::Cloud bare;
  bare.xyz = {{0, 0, 0}, {1, 0, 0}};
  ASSERT_TRUE(phenorig::traits::WritePly(dir_ + "/bare.ply", bare));
  r = Shell(kCli + " plants-in-plot evaluate " + dir_ + "/bare.ply " + dir_ + "/bare.ply");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.text.find(dir_ + "/bare.ply: has no 'instance' field"), std::string::npos) << r.text;
  // A setting with a typo, and one out of range.
  r = Shell(kCli + " plants-in-plot " + dir_ + "/field.ply --out " + dir_ + "/x --set layer_hihg_m=0.03");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.text.find("unknown plant-instance setting 'layer_hihg_m'"), std::string::npos) << r.text;
  r = Shell(kCli + " plants-in-plot " + dir_ + "/field.ply --out " + dir_ + "/x --set voxel_m=0.5");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.text.find("voxel_m"), std::string::npos) << r.text;
  // No cloud at all.
  r = Shell(kCli + " plants-in-plot --out " + dir_ + "/x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.text.find("a cloud and --out are required"), std::string::npos) << r.text;
}

}  // namespace
