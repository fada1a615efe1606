#include "segmentation_from_labels.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

namespace phenorig::traits {

OrganSegmentation SegmentationFromLabels(const Cloud& cloud, const LabelledPoints& labels, const GraphOptions& graph_options) {
  OrganSegmentation s;
  s.graph = BuildPlantGraph(cloud, graph_options);
  const size_t n = cloud.size();
  s.organ_of_point.assign(n, static_cast<int>(OrganClass::kOther));
  s.instance_of_point.assign(n, -1);

  // The labels' instances, stems first; among stems the one reaching lowest is the main one.
  std::map<int, std::vector<uint32_t>> points_of;
  std::map<int, int> class_of;
  for (uint32_t i = 0; i < n; ++i)
    if (labels.instance[i] >= 0) points_of[labels.instance[i]].push_back(i), class_of[labels.instance[i]] = labels.organ[i];
  auto lowest = [&](int label) {
    float z = std::numeric_limits<float>::infinity();
    for (uint32_t i : points_of[label]) z = std::min(z, cloud.xyz[i].z());
    return z;
  };
  std::vector<int> order;
  for (const auto& [label, points] : points_of) order.push_back(label);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const bool stem_a = class_of[a] == static_cast<int>(OrganClass::kStem), stem_b = class_of[b] == static_cast<int>(OrganClass::kStem);
    if (stem_a != stem_b) return stem_a;
    return stem_a && lowest(a) < lowest(b);
  });

  const Eigen::Vector3d no_attachment = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int label : order) {
    OrganRecord r;
    r.instance = static_cast<int>(s.organs.size());
    r.organ = static_cast<OrganClass>(class_of[label]);
    std::set<uint32_t> nodes;
    for (uint32_t i : points_of[label]) {
      nodes.insert(s.graph.node_of_point[i]);
      s.organ_of_point[i] = class_of[label];
      s.instance_of_point[i] = r.instance;
    }
    r.nodes.assign(nodes.begin(), nodes.end());
    r.attachment = no_attachment;
    if (r.organ == OrganClass::kStem) {
      r.stem = r.instance;
      r.tiller = r.instance > 0;
      const uint32_t base = *std::min_element(points_of[label].begin(), points_of[label].end(),
                                              [&](uint32_t a, uint32_t b) { return cloud.xyz[a].z() < cloud.xyz[b].z(); });
      r.insertion = cloud.xyz[base].cast<double>();
    } else {
      // Inserted at its graph node nearest the main stem's nodes (its lowest point without a stem).
      r.stem = s.organs.empty() || s.organs[0].organ != OrganClass::kStem ? -1 : 0;
      r.on_stem = r.stem == 0;
      if (r.stem == 0) {
        double best_d = std::numeric_limits<double>::infinity();
        for (uint32_t a : r.nodes)
          for (uint32_t k : s.organs[0].nodes) {
            const double d = (s.graph.nodes[a] - s.graph.nodes[k]).squaredNorm();
            if (d < best_d) best_d = d, r.insertion = s.graph.nodes[a].cast<double>();
          }
      } else {
        r.insertion = Eigen::Vector3d(0, 0, std::numeric_limits<double>::infinity());
        for (uint32_t i : points_of[label])
          if (cloud.xyz[i].z() < r.insertion.z()) r.insertion = cloud.xyz[i].cast<double>();
      }
    }
    s.organs.push_back(std::move(r));
  }
  if (s.organs.empty() || s.organs[0].organ != OrganClass::kStem) s.notes.push_back("the method found no stem");
  return s;
}

}  // namespace phenorig::traits
