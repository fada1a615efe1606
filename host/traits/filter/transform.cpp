#include "transform.hpp"

#include <fstream>
#include <sstream>

namespace phenorig::traits {

void Apply(const Transform& t, Cloud& cloud) {
  const Eigen::Matrix3f r = t.rotation().cast<float>();
  // A cloud with an origin (field coordinates) moves its origin, in double, and turns its
  // points about it: R (o + p) + t = (R o + t) + R p, with no large number in float.
  const bool field = cloud.has_origin();
  const Eigen::Vector3f s = field ? Eigen::Vector3f::Zero() : Eigen::Vector3f(t.translation().cast<float>());
  if (field) cloud.origin = t.rotation() * cloud.origin + t.translation();
  for (auto& p : cloud.xyz) p = r * p + s;
  for (auto& n : cloud.normals) n = r * n;
}

void ApplyScale(double factor, Cloud& cloud) {
  cloud.origin *= factor;
  for (auto& p : cloud.xyz) p *= static_cast<float>(factor);
}

Result<Transform> ParseTransform(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i)
    if (!(in >> m(i / 4, i % 4)))
      return Fail(ErrorCode::kInvalidArgument, where + ": a transform is 16 numbers (4 rows of 4); found " + std::to_string(i));
  std::string extra;
  if (in >> extra) return Fail(ErrorCode::kInvalidArgument, where + ": more than 16 numbers ('" + extra + "')");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    return Fail(ErrorCode::kInvalidArgument, where + ": the last row must be 0 0 0 1");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0)
    return Fail(ErrorCode::kInvalidArgument, where + ": the upper 3x3 is not a rotation (scale with 'filter scale')");
  Transform t = Transform::Identity();
  t.linear() = r;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

Result<Transform> ReadTransform(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot open for reading");
  std::stringstream text;
  text << in.rdbuf();
  return ParseTransform(text.str(), path);
}

Result<void> WriteTransform(const std::string& path, const Transform& t) {
  std::ofstream out(path);
  out.precision(17);
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r) out << m(r, 0) << " " << m(r, 1) << " " << m(r, 2) << " " << m(r, 3) << "\n";
  if (!out) return Fail(ErrorCode::kIo, path + ": write failed");
  return {};
}

}  // namespace phenorig::traits
