// The rig's reference object ([reference] in a rig file): what reconstruction finds in the frames
// to check the scale. Its defaults here are the ones every stage starts from (the rig file, the
// segmentation, the reconstruction), so they cannot drift apart.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace phenorig::rig {

struct ReferenceObject {
  static constexpr double kDefaultSizeM = 0.05;
  static constexpr std::array<double, 3> kDefaultRgb = {230, 40, 40};

  std::string shape = "sphere";  // sphere | cube | cylinder
  double size_m = kDefaultSizeM; // diameter or edge
  std::vector<double> colour_rgb = {kDefaultRgb.begin(), kDefaultRgb.end()};

  void Check(const std::string& where) const;
};

}  // namespace phenorig::rig
