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
// Outliers by the local density, not the cloud's spread: d_i as above; keep d_i <= ratio * the
// median of its k neighbours' own d, and the distance to the nearest point within global_ratio
// times the cloud's median of it. A
// threshold in standard deviations cuts the tail of a clean cloud, where thin stems and leaf
// margins lie (their points are sparser than a leaf's face); here a point is judged against the
// points about it, so a stem against the stem (as the local outlier factor of Breunig et al. 2000,
// "LOF: identifying density-based local outliers", judges density). The global bound takes the
// stray points that, far from any surface, only have each other about them; it is on the nearest
// neighbour, not the mean of k, because k neighbours spread far further along a line of points
// (a thin stem) than over a surface of the same spacing, and a line's end has one neighbour near.
std::vector<bool> LocalDensityOutliers(const Cloud& cloud, int k = 20, double ratio = 3.0, double global_ratio = 6.0);
// Keep points with at least min_neighbours other points within radius.
std::vector<bool> RadiusOutliers(const Cloud& cloud, double radius_m, int min_neighbours);
// Plane-fit outlier removal (Herrero-Huerta et al. 2020): fit a least-squares plane to each point's k nearest
// points, take the point's distance to it; keep distances <= mu + std_ratio * sigma.
std::vector<bool> PlaneFitOutliers(const Cloud& cloud, int k = 20, double std_ratio = 3.0);

// Unit normals from the covariance of the k nearest points (the smallest eigenvector), turned
// towards +z (clouds here are z up and seen from above or the side).
std::vector<Eigen::Vector3f> EstimateNormals(const Cloud& cloud, int k = 20);

}  // namespace phenorig::traits
