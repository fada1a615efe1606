// Our HDBSCAN against R's dbscan::hdbscan (Debian's r-cran-dbscan, Hahsler et al.) on the same
// points: the same partition, point for point (labels may be numbered differently, noise is
// noise in both). Exact agreement is expected: both build the same mutual-reachability tree and
// pick clusters by the same excess of mass, and the data have no tied distances.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "shell.hpp"
#include "traits/segment/hdbscan.hpp"

namespace phenorig::traits {
namespace {

std::vector<int> RHdbscan(const Cloud& cloud, int min_points) {
  const std::string csv = std::filesystem::temp_directory_path() / ("phenorig-hdbscan-" + std::to_string(getpid()) + ".csv");
  {
    std::ofstream out(csv);
    out.precision(9);
    for (const auto& p : cloud.xyz) out << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  const auto r = phenorig::testing::Shell("Rscript -e 'suppressMessages(library(dbscan)); x <- as.matrix(read.csv(\"" + csv +
                                          "\", header = FALSE)); cat(hdbscan(x, minPts = " + std::to_string(min_points) + ")$cluster)'");
  std::filesystem::remove(csv);
  std::istringstream in(r.text);
  std::vector<int> labels;
  for (int l; in >> l;) labels.push_back(l - 1);  // R: 0 is noise, clusters from 1
  return labels;
}

// Whether two labellings are one partition: a bijection between their clusters, noise to noise.
bool SamePartition(const std::vector<int>& a, const std::vector<int>& b, std::string* why) {
  if (a.size() != b.size()) return *why = "sizes differ", false;
  std::map<int, int> ab, ba;
  for (size_t i = 0; i < a.size(); ++i) {
    if ((a[i] < 0) != (b[i] < 0)) return *why = "point " + std::to_string(i) + " is noise in one only", false;
    if (a[i] < 0) continue;
    if (ab.emplace(a[i], b[i]).first->second != b[i] || ba.emplace(b[i], a[i]).first->second != a[i])
      return *why = "point " + std::to_string(i) + " joins different clusters", false;
  }
  return true;
}

Cloud Blobs(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> u(-1, 1);
  Cloud c;
  // Three blobs of different spread and size, a thin chain between two, uniform noise.
  const float spread[] = {0.05f, 0.12f, 0.03f};
  const int count[] = {150, 120, 60};
  const Eigen::Vector3f centre[] = {{0, 0, 0}, {0.8f, 0.1f, 0}, {0.2f, 0.7f, 0.3f}};
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < count[b]; ++i) c.xyz.push_back(centre[b] + spread[b] * Eigen::Vector3f(g(rng), g(rng), g(rng)));
  for (int i = 0; i < 40; ++i) {
    const float t = static_cast<float>(i) / 40;
    c.xyz.push_back(Eigen::Vector3f(0.8f * t, 0.1f * t, 0) + 0.01f * Eigen::Vector3f(g(rng), g(rng), g(rng)));
  }
  for (int i = 0; i < 30; ++i) c.xyz.emplace_back(u(rng), u(rng), u(rng));
  return c;
}

TEST(RHdbscan, TheSamePartitionAsRsDbscanPackage) {
  for (uint64_t seed : {1, 2, 3})
    for (int min_points : {5, 10, 25}) {
      const Cloud c = Blobs(seed);
      const std::vector<int> theirs = RHdbscan(c, min_points);
      ASSERT_EQ(theirs.size(), c.size()) << "Rscript with r-cran-dbscan did not answer (tools/install-deps.sh installs it)";
      const Clustering ours = Hdbscan(c, min_points);
      std::string why;
      EXPECT_TRUE(SamePartition(ours.labels, theirs, &why)) << "seed " << seed << ", minPts " << min_points << ": " << why;
      int clusters = 0;
      for (int l : theirs) clusters = std::max(clusters, l + 1);
      EXPECT_EQ(ours.clusters, clusters) << "seed " << seed << ", minPts " << min_points;
    }
}

}  // namespace
}  // namespace phenorig::traits
