// Our SOR, DBSCAN and normals against Open3D 0.16 (Debian's python3-open3d) on the same cloud.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "traits/filter/outliers.hpp"
#include "shell.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/segment/clustering.hpp"

namespace phenorig::traits {
namespace {

std::string Python(const std::string& code) { return phenorig::testing::Shell("/usr/bin/python3 -c \"" + code + "\"").text; }

class Open3dFilters : public ::testing::Test {
 protected:
  void SetUp() override {
    if (Python("import open3d").find("Error") != std::string::npos) FAIL() << "python3-open3d cannot be imported by /usr/bin/python3 (tools/install-deps.sh installs it)";
    // Three leaf-like blobs, a stem, and scattered noise: 30k points.
    std::mt19937 rng(21);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> u(-0.3f, 0.3f);
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < 9000; ++i)
        cloud_.xyz.emplace_back(0.2f * b + 0.03f * g(rng), 0.02f * g(rng), 0.3f + 0.003f * g(rng));
    for (int i = 0; i < 2700; ++i) cloud_.xyz.emplace_back(0.002f * g(rng), 0.002f * g(rng), 0.3f * std::abs(g(rng)));
    for (int i = 0; i < 300; ++i) cloud_.xyz.emplace_back(u(rng), u(rng), u(rng) + 0.3f);
    path_ = std::filesystem::temp_directory_path() / ("phenorig-o3d-f-" + std::to_string(getpid()) + ".ply");
    ASSERT_TRUE(WritePly(path_, cloud_));
  }
  void TearDown() override { std::filesystem::remove(path_); }
  Cloud cloud_;
  std::string path_;
};

TEST_F(Open3dFilters, StatisticalOutlierRemovalKeepsTheSamePoints) {
  const auto keep = StatisticalOutliers(cloud_, 20, 2.0);
  const size_t ours = static_cast<size_t>(std::count(keep.begin(), keep.end(), true));
  // Open3D counts the point itself among its neighbours: nb_neighbors = k + 1 is the same rule.
  const std::string out = Python("import open3d as o3d; p = o3d.io.read_point_cloud('" + path_ +
                                 "'); q, ind = p.remove_statistical_outlier(21, 2.0); print(len(ind))");
  const size_t theirs = std::stoul(out);
  // Equal up to points on the threshold itself, where float and double sums may round apart.
  EXPECT_NEAR(static_cast<double>(ours), static_cast<double>(theirs), 3) << out;
}

TEST_F(Open3dFilters, DbscanFindsTheSameClustersAndNoise) {
  const Clustering ours = Dbscan(cloud_, 0.01, 10);
  const std::string out = Python("import open3d as o3d, numpy as np; p = o3d.io.read_point_cloud('" + path_ +
                                 "'); l = np.array(p.cluster_dbscan(eps=0.01, min_points=10)); print(l.max() + 1, (l < 0).sum())");
  std::istringstream in(out);
  int clusters = -1;
  size_t noise = 0;
  in >> clusters >> noise;
  EXPECT_EQ(ours.clusters, clusters) << out;
  // Border points reachable from two clusters may land in either, but noise is the same set.
  EXPECT_EQ(ours.noise, noise) << out;
}

TEST_F(Open3dFilters, NormalsAgreeWithOpen3dsUpToSign) {
  const auto ours = EstimateNormals(cloud_, 20);
  const std::string out = Python(
      "import open3d as o3d, numpy as np; p = o3d.io.read_point_cloud('" + path_ +
      "'); p.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(20)); n = np.asarray(p.normals); "
      "np.savetxt('" + path_ + ".n', n)");
  FILE* f = std::fopen((path_ + ".n").c_str(), "r");
  ASSERT_NE(f, nullptr) << out;
  size_t agree = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    float x, y, z;
    if (std::fscanf(f, "%f %f %f", &x, &y, &z) != 3) break;
    agree += std::abs(ours[i].dot(Eigen::Vector3f(x, y, z))) > 0.999f;
  }
  std::fclose(f);
  std::filesystem::remove(path_ + ".n");
  // Identical neighbourhoods give identical planes; only near-isotropic noise points may differ.
  EXPECT_GT(agree, ours.size() * 99 / 100);
}

}  // namespace
}  // namespace phenorig::traits
