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
  // Where the points are: point i lies at origin + xyz[i]. Field coordinates (UTM northings near
  // 5e6 m) would round to half a metre in float; with the origin near the points, float keeps
  // them to micrometres over any plot. Zero for a plant on the rig.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::string crs;  // the coordinate reference system: WKT, or "EPSG:n"; empty when unknown
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::array<uint8_t, 3>> rgb;   // empty or one per point
  std::vector<Eigen::Vector3f> normals;      // empty or one per point
  std::map<std::string, std::vector<float>> scalars;  // each one per point

  size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool has_rgb() const { return !rgb.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool has_origin() const { return !origin.isZero(); }
  Eigen::Vector3d World(size_t i) const { return origin + xyz[i].cast<double>(); }
  // Keeps the points whose keep[i] is true, in every field alike.
  void Filter(const std::vector<bool>& keep);
};

// Coordinates farther from zero than this get an origin: float's step below it is under 8e-6 m.
inline constexpr double kOriginFreeExtentM = 100;

// An origin for points spanning [lo, hi]: per axis, zero where the points lie within
// kOriginFreeExtentM of zero, else lo rounded down to a whole metre (so the origin is exact in
// every format and points keep small, positive offsets from it).
Eigen::Vector3d OriginFor(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

}  // namespace phenorig::traits
