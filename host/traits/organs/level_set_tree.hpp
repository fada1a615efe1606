// The geodesic level sets of a plant graph as a tree (Verroust and Lazarus 2000, "Extracting
// skeletal curves from 3D scattered data"): the nodes are binned by their distance from the base,
// each bin's connected parts are slices, and a slice's parent is the slice its nearest-to-base
// node is reached from. A stem is a chain of thin round slices; where the tree branches, an organ
// leaves it.
#pragma once
#include <Eigen/Core>

#include <vector>

#include "plant_graph.hpp"

namespace phenorig::traits {

struct Slice {
  std::vector<uint32_t> nodes;
  int parent = -1;
  std::vector<int> children;
  Eigen::Vector3d centroid{0, 0, 0};
  Eigen::Vector3d direction{0, 0, 1};  // from the parent's centroid (the root's: up)
  double radius_m = 0;                 // farthest node from the axis through the centroid along direction
  double roundness = 0;                // least over greatest spread across that axis: 1 a ring, 0 a line
  double geodesic_m = 0;               // of its nearest-to-base node
  double reach_m = 0;                  // the greatest geodesic distance in its subtree, less its own
  size_t subtree_nodes = 0;
};

struct LevelSetTree {
  std::vector<Slice> slices;       // a parent before its children
  std::vector<int> slice_of_node;  // -1 for unreached nodes
  int root = 0;
};

LevelSetTree BuildLevelSetTree(const PlantGraph& graph, double slice_m);

}  // namespace phenorig::traits
