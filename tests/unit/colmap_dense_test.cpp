// COLMAP's dense step (host/recon/colmap_dense.hpp). Its stereo needs CUDA, which neither
// Debian's COLMAP nor these machines have, so the commands are exercised against a stand-in
// program: it records the arguments it gets and writes the fused cloud a CUDA COLMAP would. What
// is checked is ours: the build read from the banner, the commands and options sent, the fused
// cloud read back, and each failure named.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "recon/colmap_dense.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::recon {
namespace {
namespace fs = std::filesystem;

TEST(ColmapDense, TheBannerSaysWhichBuild) {
  // Debian 12's COLMAP 3.8, and the same banner from a CUDA build.
  EXPECT_EQ(CudaInBanner("COLMAP 3.8 -- Structure-from-Motion and Multi-View Stereo\n"
                         "              (Commit Unknown on Unknown without CUDA)\n"),
            false);
  EXPECT_EQ(CudaInBanner("COLMAP 3.8 -- Structure-from-Motion and Multi-View Stereo\n"
                         "              (Commit 31df46c on 2023-01-31 with CUDA)\n"),
            true);
  EXPECT_EQ(CudaInBanner("usage: colmap [command]\n"), std::nullopt);
}

TEST(ColmapDense, TheInstalledColmapIsAsked) {
  const auto colmap = FindColmap();
  if (!colmap) FAIL() << "COLMAP is not installed (tools/install-deps.sh installs it)";
  auto cuda = ColmapHasCuda(*colmap, testing::TempDir() + "/colmap_banner.log");
  ASSERT_TRUE(cuda) << cuda.error().message;
  EXPECT_FALSE(*cuda) << "Debian builds COLMAP without CUDA";
  auto not_colmap = ColmapHasCuda("/bin/true", testing::TempDir() + "/true_banner.log");
  ASSERT_FALSE(not_colmap);
  EXPECT_NE(not_colmap.error().message.find("neither \"with CUDA\" nor \"without CUDA\""), std::string::npos);
}

// The stand-in: records "COMMAND ARGS..." per call; stereo_fusion copies `fused` to its
// --output_path (unless it is empty); `fail` names a command that exits 1.
struct StandIn {
  std::string dir, program, args_log;
  StandIn(const std::string& name, const std::string& fused, const std::string& fail = "") {
    dir = testing::TempDir() + "/colmap_standin_" + name;
    fs::remove_all(dir);
    fs::create_directories(dir + "/workspace");
    program = dir + "/colmap";
    args_log = dir + "/args.txt";
    std::ofstream(program) << "#!/bin/sh\n"
                           << "echo \"$@\" >> '" << args_log << "'\n"
                           << "[ \"$1\" = '" << fail << "' ] && { echo 'ERROR: failed'; exit 1; }\n"
                           << "if [ \"$1\" = stereo_fusion ] && [ -n '" << fused << "' ]; then\n"
                           << "  while [ $# -gt 0 ]; do [ \"$1\" = --output_path ] && out=$2; shift; done\n"
                           << "  cp '" << fused << "' \"$out\"\n"
                           << "fi\n";
    chmod(program.c_str(), 0755);
  }
  std::string Args() const {
    std::ifstream in(args_log);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

std::string FusedCloud(const std::string& name, bool with_colours) {
  traits::Cloud c;
  for (int i = 0; i < 50; ++i) {
    c.xyz.emplace_back(0.001f * i, 0.0f, 0.05f);
    if (with_colours) c.rgb.push_back({40, static_cast<uint8_t>(100 + i), 30});
  }
  const std::string path = testing::TempDir() + "/" + name + ".ply";
  EXPECT_TRUE(traits::WritePly(path, c));
  return path;
}

TEST(ColmapDense, PatchMatchThenFusionRunInTheWorkspaceAndTheFusedCloudComesBack) {
  const StandIn colmap("ok", FusedCloud("fused_src", true));
  const std::string ws = colmap.dir + "/workspace";
  auto cloud = DenseStereoInWorkspace(colmap.program, ws, colmap.dir + "/colmap.log", {});
  ASSERT_TRUE(cloud) << cloud.error().message;
  ASSERT_EQ(cloud->size(), 50u);
  EXPECT_EQ(cloud->rgb[7][1], 107);
  EXPECT_NEAR(cloud->xyz[7].x(), 0.007, 1e-6);
  EXPECT_TRUE(fs::exists(ws + "/fused.ply")) << "the fused cloud stays in the workspace";
  // Geometric consistency on; fusion from the geometric maps.
  EXPECT_EQ(colmap.Args(), "patch_match_stereo --workspace_path " + ws + " --workspace_format COLMAP --PatchMatchStereo.geom_consistency 1\n"
                           "stereo_fusion --workspace_path " + ws + " --workspace_format COLMAP --input_type geometric --output_path " + ws + "/fused.ply\n");
}

TEST(ColmapDense, UndistortionComesFirstWhenStartingFromAModel) {
  const StandIn colmap("model", FusedCloud("fused_src2", true));
  auto cloud = DenseStereo(colmap.program, "/scan/images", "/scan/colmap/sparse", colmap.dir + "/ws", colmap.dir + "/colmap.log", {});
  ASSERT_TRUE(cloud) << cloud.error().message;
  EXPECT_EQ(colmap.Args().substr(0, colmap.Args().find('\n')),
            "image_undistorter --image_path /scan/images --input_path /scan/colmap/sparse --output_path " + colmap.dir +
                "/ws --output_type COLMAP");
}

TEST(ColmapDense, EachFailureIsNamed) {
  {
    const StandIn colmap("fails", FusedCloud("fused_src3", true), "patch_match_stereo");
    auto r = DenseStereoInWorkspace(colmap.program, colmap.dir + "/workspace", colmap.dir + "/colmap.log", {});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("COLMAP patch_match_stereo failed (exit 1)"), std::string::npos) << r.error().message;
    EXPECT_EQ(colmap.Args().find("stereo_fusion"), std::string::npos) << "no fusion after a failed stereo";
  }
  {
    const StandIn colmap("nothing", "");
    auto r = DenseStereoInWorkspace(colmap.program, colmap.dir + "/workspace", colmap.dir + "/colmap.log", {});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("stereo_fusion wrote no " + colmap.dir + "/workspace/fused.ply"), std::string::npos)
        << r.error().message;
  }
  {
    const StandIn colmap("grey", FusedCloud("fused_grey", false));
    auto r = DenseStereoInWorkspace(colmap.program, colmap.dir + "/workspace", colmap.dir + "/colmap.log", {});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("has no colours"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace phenorig::recon
