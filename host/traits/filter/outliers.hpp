// Outlier removal. Each returns a keep mask (true = keep) for Cloud::Filter, so a caller can
// also count or label what was dropped.
#pragma once
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

// Statistical outlier removal (Herrero-Huerta et al. 2020; Li et al. 2025; Shreeshan et al. 2020): d_i = mean distance to the k nearest other
// points; keep d_i <= mu + std_ratio * sigma over all points (sigma with n - 1). Equals Open3D's
// remove_statistical_outlier(nb_neighbors = k + 1, std_ratio), whose k counts the point itself.
std::vector<bool> StatisticalOutliers(const Cloud& cloud, int k = 20, double std_ratio = 2.0);
// Keep points with at least min_neighbours other points within radius.
std::vector<bool> RadiusOutliers(const Cloud& cloud, double radius_m, int min_neighbours);
// Plane-fit outlier removal (Herrero-Huerta et al. 2020): fit a least-squares plane to each point's k nearest
// points, take the point's distance to it; keep distances <= mu + std_ratio * sigma.
std::vector<bool> PlaneFitOutliers(const Cloud& cloud, int k = 20, double std_ratio = 3.0);

// Unit normals from the covariance of the k nearest points (the smallest eigenvector), turned
// towards +z (clouds here are z up and seen from above or the side).
std::vector<Eigen::Vector3f> EstimateNormals(const Cloud& cloud, int k = 20);

}  // namespace phenorig::traits
