// Homogeneous transforms (Li et al. 2025): 4x4 matrices of rotation and translation, applied to a
// cloud's points and normals, composed, inverted, read and written as four lines of four numbers.
#pragma once
#include <Eigen/Geometry>
#include <string>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

using Transform = Eigen::Isometry3d;  // target_from_source

void Apply(const Transform& target_from_source, Cloud& cloud);
// Scales points about the origin (normals are unchanged by a uniform scale).
void ApplyScale(double factor, Cloud& cloud);
Result<Transform> ReadTransform(const std::string& path);
Result<void> WriteTransform(const std::string& path, const Transform& t);
// Parses 16 numbers, row by row; the last row must be 0 0 0 1 and the rotation orthonormal.
Result<Transform> ParseTransform(const std::string& text, const std::string& where);

}  // namespace phenorig::traits
