// HDBSCAN (Campello R.J.G.B., Moulavi D., Sander J. (2013), "Density-based clustering based on
// hierarchical density estimates", PAKDD 2013, LNCS 7819:160-172): the minimum spanning tree of
// the mutual reachability distances, its single-linkage hierarchy condensed to clusters of at
// least min_points, and the clusters of greatest stability (excess of mass) chosen from it.
// Conventions of R's dbscan::hdbscan (Hahsler et al.), which checks this one: a point's core
// distance is its distance to the min_points-th nearest point counting itself, min_points is
// also the smallest cluster, and the whole data set is never one cluster.
#pragma once
#include "clustering.hpp"

namespace phenorig::traits {

// Exact: the spanning tree is Prim's over all pairs, O(n^2) time and O(n) memory, so it is meant
// for up to some ten thousand points (a coarse voxel grid of a plot, the localisation layer).
Clustering Hdbscan(const Cloud& cloud, int min_points);

}  // namespace phenorig::traits
