// Open3D (Debian's python3-open3d, through /usr/bin/python3) reads the PLY files we write: the
// point count, a coordinate, a colour and a normal must come back as written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::traits {
namespace {

std::string Shell(const std::string& command) { return phenorig::testing::Shell(command).text; }

TEST(Open3dPeer, ReadsOurBinaryPly) {
  if (Shell("/usr/bin/python3 -c 'import open3d'").find("Error") != std::string::npos)
    FAIL() << "python3-open3d cannot be imported by /usr/bin/python3 (tools/install-deps.sh installs it)";
  Cloud c;
  for (int i = 0; i < 500; ++i) {
    c.xyz.emplace_back(i * 0.002f, 0.5f, 0.25f);
    c.rgb.push_back({255, static_cast<uint8_t>(i % 256), 0});
    c.normals.emplace_back(0, 1, 0);
  }
  c.scalars["label"] = std::vector<float>(500, 2.0f);
  const std::string path = std::filesystem::temp_directory_path() / ("phenorig-o3d-" + std::to_string(getpid()) + ".ply");
  ASSERT_TRUE(WritePly(path, c));
  const std::string out = Shell(
      "/usr/bin/python3 -c \"import open3d as o3d; p = o3d.io.read_point_cloud('" + path +
      "'); import numpy as np; x = np.asarray(p.points); c = np.asarray(p.colors); n = np.asarray(p.normals); "
      "print(len(x), round(x[100][0], 6), round(c[100][1] * 255), round(n[3][1], 3))\"");
  std::filesystem::remove(path);
  EXPECT_NE(out.find("500 0.2 100 1.0"), std::string::npos) << out;
}

}  // namespace
}  // namespace phenorig::traits
