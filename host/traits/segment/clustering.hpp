// Clustering into labelled groups: -1 is noise (or a cluster too small or too large), clusters
// are numbered 0, 1, ... by decreasing size.
#pragma once
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct Clustering {
  std::vector<int> labels;  // one per point
  int clusters = 0;
  size_t noise = 0;
};

// DBSCAN (Ester et al. 1996) with Open3D's conventions: a point's neighbourhood is every point
// within eps including itself; a core point has at least min_points in it; border points join
// the first cluster that reaches them.
Clustering Dbscan(const Cloud& cloud, double eps_m, int min_points);
// Euclidean clustering (PCL's EuclideanClusterExtraction): connected components of the graph
// joining points closer than tolerance; components outside [min_size, max_size] become noise.
Clustering EuclideanClusters(const Cloud& cloud, double tolerance_m, size_t min_size = 1, size_t max_size = SIZE_MAX);
// Renumbers clusters 0, 1, ... by decreasing size (ties by first point) and counts the noise.
void RenumberBySize(Clustering& clustering);
// The data-driven DBSCAN radius of the cotton paper (Liu et al. 2026):
// eps = (T * MinPts * Gamma(n/2 + 1) / (m * sqrt(pi^n)))^(1/n), T the bounding volume of the
// points in n = 3 dimensions and m their count.
double DbscanEpsFromData(const Cloud& cloud, int min_points);

}  // namespace phenorig::traits
