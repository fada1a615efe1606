// A point cloud as the trait engine sees it: positions in metres (z up once levelled), optional
// colours and normals, and any number of named per-point scalar fields (intensity, labels,
// roughness, PlantEye's xpos and profile, ...). Struct of arrays, so a trait touches only what
// it reads.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace phenorig::traits {

struct Cloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::array<uint8_t, 3>> rgb;   // empty or one per point
  std::vector<Eigen::Vector3f> normals;      // empty or one per point
  std::map<std::string, std::vector<float>> scalars;  // each one per point

  size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool has_rgb() const { return !rgb.empty(); }
  bool has_normals() const { return !normals.empty(); }
  // Keeps the points whose keep[i] is true, in every field alike.
  void Filter(const std::vector<bool>& keep);
};

}  // namespace phenorig::traits
