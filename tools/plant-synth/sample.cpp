#include "sample.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace phenorig::synth {

traits::Cloud SampleMesh(const Mesh& mesh, const SampleOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) cumulative[f] = total += mesh.FaceArea(f);
  const auto n = static_cast<size_t>(std::llround(total * o.density_per_m2));
  traits::Cloud c;
  std::vector<float>& organ = c.scalars["organ"];
  std::vector<float>& instance = c.scalars["instance"];
  for (size_t i = 0; i < n; ++i) {
    const size_t f = static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) - cumulative.begin());
    const Face& face = mesh.faces[std::min(f, mesh.faces.size() - 1)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3d& p0 = mesh.vertices[face.v[0]];
    Eigen::Vector3d p = p0 + a * (mesh.vertices[face.v[1]] - p0) + b * (mesh.vertices[face.v[2]] - p0);
    if (o.noise_m > 0) p += o.noise_m * Eigen::Vector3d(g(rng), g(rng), g(rng));
    c.xyz.push_back(p.cast<float>());
    c.rgb.push_back(face.rgb);
    organ.push_back(static_cast<float>(face.organ));
    instance.push_back(static_cast<float>(face.instance));
  }
  if (o.holes > 0 && !c.empty()) {
    std::vector<Eigen::Vector3f> centres;
    for (int h = 0; h < o.holes; ++h) centres.push_back(c.xyz[static_cast<size_t>(u(rng) * (c.size() - 1))]);
    std::vector<bool> keep(c.size(), true);
    const auto r2 = static_cast<float>(o.hole_radius_m * o.hole_radius_m);
    for (size_t i = 0; i < c.size(); ++i)
      for (const auto& centre : centres)
        if ((c.xyz[i] - centre).squaredNorm() < r2) keep[i] = false;
    c.Filter(keep);
  }
  if (o.outlier_fraction > 0 && AddUniformOutliers(c, o.outlier_fraction, rng) > 0) {
    c.scalars["organ"].resize(c.size(), -1);
    c.scalars["instance"].resize(c.size(), -1);
  }
  return c;
}

size_t AddUniformOutliers(traits::Cloud& c, double fraction, std::mt19937_64& rng) {
  if (c.empty()) return 0;
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::Vector3f lo = c.xyz[0], hi = c.xyz[0];
  for (const auto& p : c.xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const auto extra = static_cast<size_t>(fraction * static_cast<double>(c.size()));
  for (size_t i = 0; i < extra; ++i) {
    c.xyz.push_back(lo + (hi - lo).cwiseProduct(Eigen::Vector3f(u(rng), u(rng), u(rng))));
    c.rgb.push_back({static_cast<uint8_t>(u(rng) * 255), static_cast<uint8_t>(u(rng) * 255), static_cast<uint8_t>(u(rng) * 255)});
  }
  return extra;
}

}  // namespace phenorig::synth
