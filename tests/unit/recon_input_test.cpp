// Reconstruction's answers to bad scan folders: one message naming what and where, and what was
// already known kept in recon.json.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "recon/colmap_runner.hpp"
#include "recon/recon_pipeline.hpp"

namespace phenorig::recon {
namespace {
namespace fs = std::filesystem;

std::string Folder(const std::string& name) {
  const std::string dir = testing::TempDir() + "/recon_input_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir + "/images");
  return dir;
}

void WriteRecord(const std::string& dir, int planned, const std::vector<std::string>& files) {
  nlohmann::json frames = nlohmann::json::array();
  for (size_t i = 0; i < files.size(); ++i) frames.push_back({{"file", files[i]}, {"index", i}, {"angle_deg", 10.0 * i}});
  std::vector<double> m = {1, 0, 0, 0, 0, 0, -1, 0.5, 0, 1, 0, 1.4, 0, 0, 0, 1};
  nlohmann::json j = {{"camera", {{"width", 64}, {"height", 48}, {"fx", 80}, {"fy", 80}, {"cx", 31.5}, {"cy", 23.5},
                                  {"world_to_camera", m}}},
                      {"images_planned", planned}, {"frames", frames}};
  std::ofstream(dir + "/scan.json") << j.dump();
}

TEST(ReconInput, AFolderWithoutAScanRecordIsNamed) {
  const std::string dir = Folder("norecord");
  auto r = ReconstructScan(dir, dir + "/recon", {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(dir + "/scan.json"), std::string::npos) << r.error().message;
}

TEST(ReconInput, AListedFrameThatIsNotThereIsNamed) {
  const std::string dir = Folder("missingframe");
  WriteRecord(dir, 3, {"images/000_000.00.png"});
  auto r = ReconstructScan(dir, dir + "/recon", {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("images/000_000.00.png is listed but missing"), std::string::npos) << r.error().message;
}

TEST(ReconInput, TooFewFramesFailsAndSaysSoInRecon_json) {
  const std::string dir = Folder("toofew");
  for (const char* f : {"images/000_000.00.png", "images/001_010.00.png"}) std::ofstream(dir + "/" + f) << "x";
  WriteRecord(dir, 36, {"images/000_000.00.png", "images/001_010.00.png"});
  auto r = ReconstructScan(dir, dir + "/recon", {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("at least 3"), std::string::npos) << r.error().message;
  std::ifstream in(dir + "/recon/recon.json");
  ASSERT_TRUE(in) << "recon.json records the failure";
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["images_total"], 36);
  EXPECT_TRUE(j.contains("failure"));
}

TEST(ReconInput, AnUnreadableImageIsNamed) {
  const std::string dir = Folder("badimage");
  std::vector<std::string> files;
  for (int i = 0; i < 3; ++i) {
    files.push_back("images/00" + std::to_string(i) + ".png");
    std::ofstream(dir + "/" + files.back()) << "not a png";
  }
  WriteRecord(dir, 3, files);
  auto r = ReconstructScan(dir, dir + "/recon", {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cannot read the image"), std::string::npos) << r.error().message;
}

// Three blank frames: readable, and nothing in them.
std::string BlankScan(const std::string& name) {
  const std::string dir = Folder(name);
  std::vector<std::string> files;
  for (int i = 0; i < 3; ++i) {
    files.push_back("images/00" + std::to_string(i) + ".png");
    cv::imwrite(dir + "/" + files.back(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(120, 80, 70)));
  }
  WriteRecord(dir, 3, files);
  return dir;
}

TEST(ReconInput, ColmapRequiredButMissingIsNamedAndRecorded) {
  const std::string dir = BlankScan("nocolmap");
  ReconOptions o;
  o.sparse = recon::SparseStage::kColmap;
  o.colmap.binary = "/nonexistent/colmap";
  auto r = ReconstructScan(dir, dir + "/recon", o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("COLMAP not found ('/nonexistent/colmap')"), std::string::npos) << r.error().message;
  std::ifstream in(dir + "/recon/recon.json");
  EXPECT_TRUE(nlohmann::json::parse(in).contains("failure"));
}

TEST(ReconInput, WithoutColmapTheSparseStageIsSkippedAndSaidSo) {
  const std::string dir = BlankScan("autocolmap");
  ReconOptions o;
  o.colmap.binary = "/nonexistent/colmap";  // "auto": go on without it
  auto r = ReconstructScan(dir, dir + "/recon", o);
  ASSERT_FALSE(r);  // blank frames: nothing to carve
  EXPECT_NE(r.error().message.find("no plant-coloured points"), std::string::npos) << r.error().message;
  std::ifstream in(dir + "/recon/recon.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NE(j["colmap"]["skipped"].get<std::string>().find("COLMAP not found"), std::string::npos);
}

// COLMAP's dense stereo needs CUDA; Debian's COLMAP has none. Asking for it must say so before
// any work, in the CLI's message and in recon.json.
TEST(ReconInput, DenseStereoWithACOLMAPWithoutCudaIsRefusedWithTheReason) {
  if (!FindColmap()) FAIL() << "COLMAP is not installed (tools/install-deps.sh installs it)";
  const std::string dir = BlankScan("densenocuda");
  ReconOptions o;
  o.dense = recon::DenseStep::kColmap;
  auto r = ReconstructScan(dir, dir + "/recon", o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("was built without CUDA"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("--dense carving"), std::string::npos) << r.error().message;
  std::ifstream in(dir + "/recon/recon.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NE(j["failure"].get<std::string>().find("without CUDA"), std::string::npos);
  EXPECT_FALSE(j.contains("images_registered")) << "refused before the frames were read";

  o.sparse = recon::SparseStage::kNone;
  auto none = ReconstructScan(dir, dir + "/recon", o);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("not with --sparse none"), std::string::npos) << none.error().message;
}

}  // namespace
}  // namespace phenorig::recon

namespace phenorig {
namespace {

// A plant-sized blob, a piece 1 cm off it (a leaf tip carving parted from its leaf) and a piece
// 20 cm above (a stray held up by noise): the tip stays, the stray goes.
TEST(StrayPieces, APieceNearThePlantStaysAndOneFarAwayGoes) {
  traits::Cloud plant;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plant.xyz.emplace_back(0.002f * i, 0.002f * j, 0.1f);  // 4 x 4 cm, 2 mm apart
  for (int i = 0; i < 3; ++i) plant.xyz.emplace_back(0.05f + 0.002f * i, 0.0f, 0.1f);    // 1.2 cm past its edge
  for (int i = 0; i < 5; ++i) plant.xyz.emplace_back(0.002f * i, 0.0f, 0.3f);            // 20 cm above
  EXPECT_EQ(recon::RemoveStrayPieces(plant, 0.004, 0.02), 5u);
  ASSERT_EQ(plant.size(), 403u);
  for (const auto& p : plant.xyz) EXPECT_LT(p.z(), 0.2f);
  // One piece alone is the plant, whatever its size.
  traits::Cloud alone;
  alone.xyz = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.001f, 0, 0)};
  EXPECT_EQ(recon::RemoveStrayPieces(alone, 0.004, 0.02), 0u);
}

}  // namespace
}  // namespace phenorig
