// `phenorig model` as a user runs it on a traits table: the fixed JSON keys, the stage filter,
// CSV output, and one clear line for each bad table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "shell.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";

class ModelCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("phenorig-model-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    // 30 plants at R4 (yield = 3 + 500 volume + noise) and 5 at R2 with yields that would
    // spoil the fit if they were not filtered out.
    std::ofstream t(Path("traits.csv"));
    t << "plant_id,genotype,stage,volume_m3,height_m,yield\n";
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0, 1);
    std::normal_distribution<double> g(0, 0.2);
    for (int i = 0; i < 30; ++i) {
      const double v = 0.002 + 0.01 * u(rng), h = 0.3 + 0.5 * u(rng);
      t << "P" << i << ",G" << i % 2 << ",R4," << v << ',' << h << ',' << 3 + 500 * v + g(rng) << '\n';
    }
    for (int i = 0; i < 5; ++i) t << "Q" << i << ",G0,R2,0.01,0.5,100\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(ModelCli, StepwiseGivesEveryKeyOnOneStage) {
  const Output r = Shell(kCli + " model stepwise --data " + Path("traits.csv") + " --response yield --stage R4 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  for (const char* key : {"response", "n", "selected", "coefficients", "r2", "adj_r2", "rmse", "mae", "aic", "loocv", "steps"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"r2", "rmse", "rrmse", "ase", "mpse"}) EXPECT_TRUE(j["loocv"].contains(key)) << key;
  EXPECT_EQ(j["n"], 30) << "the R2 rows are filtered out";
  EXPECT_EQ(j["selected"], nlohmann::json::array({"volume_m3"}));
  // yield = 3 + 500 v + N(0, 0.2) over v in 2-12 g: slope within 4 standard errors of 500.
  const auto& slope = j["coefficients"]["volume_m3"];
  EXPECT_NEAR(slope["estimate"].get<double>(), 500, 4 * slope["std_error"].get<double>());
  for (const char* key : {"estimate", "std_error", "t", "p"}) EXPECT_TRUE(j["coefficients"]["intercept"].contains(key)) << key;
  EXPECT_EQ(j["predictions"][0]["plant_id"], "P0") << "identifiers are carried beside the predictions";
  EXPECT_FALSE(j["candidates"].dump().find("plant_id") != std::string::npos) << "identifiers are not fitted";
}

TEST_F(ModelCli, FitGivesEachFormAndEachGroup) {
  const Output r = Shell(kCli + " model fit --data " + Path("traits.csv") + " --stage R4 --x volume_m3 --y yield --group genotype 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  for (const char* form : {"linear", "power", "exponential", "poly2", "log"}) {
    ASSERT_TRUE(j["forms"].contains(form)) << form;
    EXPECT_TRUE(j["forms"][form].contains("loocv")) << form;
  }
  EXPECT_GT(j["forms"]["linear"]["r2"].get<double>(), 0.9);
  EXPECT_EQ(j["groups"]["G0"]["n"], 15);
  EXPECT_TRUE(j["groups"]["G1"]["forms"].contains("linear"));
  const Output csv = Shell(kCli + " model fit --data " + Path("traits.csv") + " --stage R4 --x volume_m3 --y yield --form linear --format csv 2>/dev/null");
  ASSERT_EQ(csv.status, 0);
  EXPECT_EQ(csv.text.substr(0, csv.text.find('\n')), "group,form,n,equation,a,b,c,r2,p,rmse,rrmse,loocv_r2,loocv_rmse,loocv_rrmse,ase,mpse");
}

TEST_F(ModelCli, ALongExportJoinedWithHandWeighedYields) {
  // The daemon's export (one row per scan and trait) and a yields table by plant: 12 plants whose
  // yield is 10 + 2000 x hull volume exactly, so the slope comes back to rounding.
  {
    std::ofstream e(Path("export.csv")), y(Path("yields.csv"));
    e << "scan,plant,genotype,date_utc,trait,value,unit\n";
    y << "plant,yield\n";
    for (int i = 0; i < 12; ++i) {
      const double volume = 0.001 * (i + 1), height = 0.3 + 0.01 * ((i * 7) % 12);
      e << i + 1 << ",P" << i << ",G,2026-07-01,convex_hull_volume_m3," << volume << ",m3\n";
      e << i + 1 << ",P" << i << ",G,2026-07-01,plant_height_m," << height << ",m\n";
      y << "P" << i << ',' << 10 + 2000 * volume << '\n';
    }
  }
  const Output r = Shell(kCli + " model stepwise --data " + Path("export.csv") + " --join " + Path("yields.csv") +
                         " --response yield --predictors convex_hull_volume_m3,plant_height_m --method forward 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.text;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_EQ(j["n"], 12);
  EXPECT_EQ(j["selected"][0], "convex_hull_volume_m3");
  EXPECT_NEAR(j["coefficients"]["convex_hull_volume_m3"]["estimate"].get<double>(), 2000, 1e-6);
  EXPECT_EQ(j["predictions"][0]["plant"], "P0");
}

TEST_F(ModelCli, BadTablesGetOneLine) {
  auto line = [&](const std::string& args) {
    const Output r = Shell(kCli + " model " + args + " 2>&1");
    EXPECT_EQ(r.status, 1) << args << ": " << r.text;
    EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 1) << r.text;
    return r.text;
  };
  EXPECT_NE(line("stepwise --data " + Path("traits.csv") + " --response biomass").find("no column 'biomass'"), std::string::npos);
  {
    std::ofstream(Path("flat.csv")) << "plant_id,yield,v\nA,1,1\nB,1,2\nC,1,3\nD,1,4\n";
  }
  EXPECT_NE(line("stepwise --data " + Path("flat.csv") + " --response yield").find("'yield' is constant"), std::string::npos);
  {
    std::ofstream(Path("words.csv")) << "plant_id,yield,v\nA,1,1\nB,heavy,2\nC,3,3\nD,4,4\n";
  }
  EXPECT_NE(line("stepwise --data " + Path("words.csv") + " --response yield").find("words.csv:3: column 'yield' holds 'heavy'"),
            std::string::npos);
  {
    std::ofstream wide(Path("wide.csv"));
    wide << "plant_id,yield,a,b,c,d,e\n";
    for (int i = 0; i < 5; ++i) wide << "P" << i << ',' << i * 1.5 << ',' << i * i << ',' << (i % 2) << ',' << i * 0.3 + (i == 2) << ',' << 7 - i * i * i << ',' << (i % 3) << "\n";
  }
  EXPECT_NE(line("stepwise --data " + Path("wide.csv") + " --response yield --method backward").find("5 predictors for 5 plants"),
            std::string::npos);
  EXPECT_NE(line("fit --data " + Path("traits.csv") + " --stage R9 --x volume_m3 --y yield").find("no row has stage 'R9'"), std::string::npos);
  EXPECT_NE(line("stepwise --data " + Path("missing.csv") + " --response yield").find("missing.csv: cannot be read"), std::string::npos);
}

}  // namespace
