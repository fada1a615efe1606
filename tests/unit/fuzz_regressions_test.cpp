// Replays every seed in tests/fuzz/corpus and every input that once broke a parser
// (tests/fuzz/regressions) through the parsers' contracts, in the ordinary build: a regression
// fails here even where no fuzzer runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "parser_contracts.hpp"

namespace phenorig::fuzzing {
namespace {
namespace fs = std::filesystem;

template <class Check>
void Replay(const std::string& target, Check check) {
  int files = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(PHENORIG_SOURCE_DIR) / "tests/fuzz" / kind / target;
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().filename() == "README.md") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::stringstream bytes;
      bytes << in.rdbuf();
      EXPECT_TRUE(check(bytes.str())) << entry.path();
      ++files;
    }
  }
  EXPECT_GT(files, 0) << "no seeds for " << target;
}

TEST(FuzzRegressions, CloudReaders) {
  Replay("cloud_ply", [](const std::string& b) { return CloudContractHolds(".ply", b); });
  Replay("cloud_pcd", [](const std::string& b) { return CloudContractHolds(".pcd", b); });
  Replay("cloud_xyz", [](const std::string& b) { return CloudContractHolds(".xyz", b); });
}

TEST(FuzzRegressions, RigFilesAndPlantImports) {
  Replay("rig_file", [](const std::string& b) { return RigFileContractHolds(b); });
  Replay("plants_csv", [](const std::string& b) { return PlantsCsvContractHolds(b); });
  Replay("traits_table", [](const std::string& b) { return TraitsTableContractHolds(b); });
}

}  // namespace
}  // namespace phenorig::fuzzing
