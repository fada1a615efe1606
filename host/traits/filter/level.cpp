#include "level.hpp"

// PCL's sample-consensus library directly, not its segmentation wrapper: libpcl_segmentation
// alone costs every phenorig process 0.1 s of dynamic linking (measured on the build machine).
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>

#include <cmath>

namespace phenorig::traits {

int LevelOptions::Iterations() const {
  const double all_in = std::pow(1 - outlier_ratio, 3);
  return std::max(1, static_cast<int>(std::ceil(std::log(1 - probability) / std::log(1 - all_in))));
}

Result<Level> FindLevel(const Cloud& cloud, const LevelOptions& o) {
  if (cloud.size() < 3) return Fail(ErrorCode::kInvalidArgument, "levelling needs at least 3 points");
  auto pc = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pc->reserve(cloud.size());
  for (const auto& p : cloud.xyz) pc->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  auto model = std::make_shared<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>(pc);
  model->setAxis(Eigen::Vector3f::UnitZ());
  model->setEpsAngle(o.max_tilt_deg * M_PI / 180);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, o.distance_m);
  ransac.setMaxIterations(o.Iterations());
  pcl::Indices inliers;
  Eigen::VectorXf coefficients;
  if (ransac.computeModel()) {
    ransac.getInliers(inliers);
    ransac.getModelCoefficients(coefficients);
    // A least-squares refit on the inliers, then the inliers of the refitted plane.
    Eigen::VectorXf refined;
    model->optimizeModelCoefficients(inliers, coefficients, refined);
    if (refined.size() == 4) coefficients = refined;
    model->selectWithinDistance(coefficients, o.distance_m, inliers);
  }
  if (inliers.size() < 3 || coefficients.size() != 4)
    return Fail(ErrorCode::kInvalidArgument, "no plane within " + std::to_string(o.max_tilt_deg) +
                                                 " degrees of horizontal found (is there ground or a table in the cloud?)");
  Eigen::Vector4d plane = coefficients.cast<double>();
  plane /= plane.head<3>().norm();
  // Orient the normal towards the majority of the points off the plane.
  long above = 0;
  for (const auto& p : cloud.xyz) {
    const double d = plane.head<3>().dot(p.cast<double>()) + plane[3];
    if (std::abs(d) > o.distance_m) above += d > 0 ? 1 : -1;
  }
  if (above < 0 || (above == 0 && plane[2] < 0)) plane = -plane;

  Level out;
  out.plane = plane;
  out.inliers = inliers.size();
  const Eigen::Vector3d n = plane.head<3>();
  out.tilt_deg = std::acos(std::clamp(n.z(), -1.0, 1.0)) * 180 / M_PI;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ());
  out.levelled_from_input = Transform::Identity();
  out.levelled_from_input.linear() = q.toRotationMatrix();
  // A point on the plane goes to z = 0: its rotated z is -d (n . p = -d, and n rotates onto z).
  out.levelled_from_input.translation() = Eigen::Vector3d(0, 0, plane[3]);
  return out;
}

}  // namespace phenorig::traits
