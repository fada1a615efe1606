// A plant cloud as a graph: the centroids of occupied cells (so a scanner's million points and a
// reconstruction's voxel surface give graphs of the same grain), joined to their neighbours, with
// the geodesic distance of every node from the plant's base. Organs are then paths and branches
// of this graph: a stem is a long thin path from the base, a leaf what branches off it.
#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "traits/cloud.hpp"

namespace phenorig::traits {

struct GraphOptions {
  double node_grid_m = 0.002;    // cell edge of the nodes
  double link_radius_m = 0.005;  // nodes closer than this are joined
  double bridge_max_m = 0.03;    // a part split off by a gap up to this wide is joined across it
  double base_radius_m = 0.03;   // the base is looked for this close to the z axis
  // Between two sheet-like nodes, an edge costs (1 + normal_penalty (1 - |cos|)) times its
  // length, so that the shortest path keeps to one leaf where two leaves touch at an angle.
  double normal_penalty = 3;
};

struct PlantGraph {
  std::vector<Eigen::Vector3f> nodes;
  std::vector<Eigen::Vector3f> normals;      // unit; of the node's neighbourhood's least spread
  std::vector<float> sheetness;              // (l1 - l0) / l2 of its neighbourhood: 1 flat, 0 not
  std::vector<uint32_t> node_of_point;       // for each cloud point
  std::vector<std::vector<std::pair<uint32_t, float>>> edges;  // neighbour, length (metres)
  uint32_t root = 0;
  std::vector<double> geodesic;              // from the root, over the penalised lengths; inf unreached
  std::vector<int32_t> parent;               // on a shortest path; -1 at the root and where unreached
  size_t bridges = 0;                        // gaps joined
  size_t unreached_nodes = 0;                // in parts farther than bridge_max_m from the rest
  std::string base_note;                     // why the base is in doubt; empty when it is where expected
  std::string other_bases_note;              // other plants' stems on the cloud's bottom; empty when none
};

// Requires a non-empty cloud and valid options.
PlantGraph BuildPlantGraph(const Cloud& cloud, const GraphOptions& options = {});

// Distances from `origin` over the graph's straight edge lengths, through the nodes `inside`
// accepts only; +inf for every node not reached.
std::vector<double> DistancesWithin(const PlantGraph& graph, uint32_t origin, const std::function<bool(uint32_t)>& inside);

// Gives each node labelled kUnlabelled the label of its nearest node along the graph whose label
// is_source accepts; one that no source reaches takes fallback's label.
inline constexpr int kUnlabelled = -2;
void SpreadLabels(const PlantGraph& graph, std::vector<int>& label, const std::function<bool(int)>& is_source,
                  const std::vector<int>& fallback);

}  // namespace phenorig::traits
