#include "organ_traits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace phenorig::traits {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ranks along each stem: insertion heights sorted, a new rank where the gap exceeds rank_gap_m.
void RankLeaves(std::vector<LeafTraits>& leaves, double gap) {
  std::sort(leaves.begin(), leaves.end(), [](const LeafTraits& a, const LeafTraits& b) {
    return a.stem != b.stem ? a.stem < b.stem : a.insertion_height_m < b.insertion_height_m;
  });
  for (size_t i = 0; i < leaves.size(); ++i) {
    const bool same_stem = i > 0 && leaves[i - 1].stem == leaves[i].stem;
    leaves[i].rank = !same_stem ? 1 : leaves[i - 1].rank + (leaves[i].insertion_height_m - leaves[i - 1].insertion_height_m > gap ? 1 : 0);
  }
}

// Haun (1973): (n - 1) + L_n / L_(n-1) over the main stem's n ranks, L the longest leaf of a rank;
// a youngest leaf as long as the one before is fully out, so the fraction is at most 1.
double HaunStage(const std::vector<LeafTraits>& leaves, int main_stem) {
  std::map<int, double> longest;
  for (const LeafTraits& l : leaves)
    if (l.stem == main_stem) longest[l.rank] = std::max(longest[l.rank], l.geometry.length_m);
  if (longest.size() < 2) return kNaN;
  const double last = std::prev(longest.end())->second, before = std::prev(longest.end(), 2)->second;
  return static_cast<double>(longest.size()) - 1 + (before > 0 ? std::min(1.0, last / before) : 1.0);
}

}  // namespace

OrganTraits MeasureOrganTraits(const Cloud& cloud, const OrganSegmentation& s, const OrganTraitOptions& o) {
  OrganTraits out;
  out.notes = s.notes;
  float z_base = std::numeric_limits<float>::infinity(), z_top = -z_base;
  for (const Eigen::Vector3f& p : cloud.xyz) z_base = std::min(z_base, p.z()), z_top = std::max(z_top, p.z());

  std::vector<std::vector<uint32_t>> points_of(s.organs.size());
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (s.instance_of_point[i] >= 0) points_of[s.instance_of_point[i]].push_back(i);

  int main_stem = -1;
  for (const OrganRecord& r : s.organs) {
    if (r.organ == OrganClass::kStem) {
      StemTraits st;
      st.instance = r.instance;
      st.tiller = r.tiller;
      float top = z_base;
      for (uint32_t n : r.nodes) top = std::max(top, s.graph.nodes[n].z());
      st.height_m = top - z_base;
      // Base diameter: twice the median radius of its first thin slices, where they are wider
      // than a node's cell (a stem one cell across is not resolved).
      std::vector<double> radii;
      for (size_t k = 0; k < r.slices.size() && radii.size() < 5; ++k) {
        const Slice& sl = s.tree.slices[r.slices[k]];
        if (sl.centroid.z() - z_base > 0.005) radii.push_back(sl.radius_m);
      }
      st.base_diameter_m = kNaN;
      if (!radii.empty()) {
        std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
        if (radii[radii.size() / 2] > 0.0015) st.base_diameter_m = 2 * radii[radii.size() / 2];
      }
      if (!r.tiller && main_stem < 0) main_stem = r.instance;
      out.stems.push_back(st);
    } else if (r.organ == OrganClass::kLeaf && !r.nodes.empty()) {  // (a leaf merged into another has none)
      LeafTraits l;
      l.instance = r.instance;
      l.stem = r.stem;
      l.insertion_height_m = r.insertion.z() - z_base;
      l.geometry = MeasureLeaf(s.graph, r.nodes, points_of[r.instance], cloud.xyz, r.attachment, o.alpha_m, o.poisson_leaves);
      out.leaves.push_back(l);
    }
  }
  RankLeaves(out.leaves, o.rank_gap_m);

  PlantOrganTraits& p = out.plant;
  p.leaf_count = static_cast<int>(out.leaves.size());
  p.tiller_count = static_cast<int>(out.stems.size());
  p.stem_height_m = main_stem >= 0 ? out.stems[0].height_m : 0;
  p.plant_height_pulled_m = std::max(p.stem_height_m, static_cast<double>(z_top - z_base));
  for (const LeafTraits& l : out.leaves) p.plant_height_pulled_m = std::max(p.plant_height_pulled_m, l.insertion_height_m + l.geometry.length_m);
  p.cotyledon_node_height_m = kNaN;
  for (const OrganRecord& r : s.organs)
    if (r.organ != OrganClass::kStem && r.stem == main_stem) {
      const double h = r.insertion.z() - z_base;
      if (!(h >= p.cotyledon_node_height_m)) p.cotyledon_node_height_m = h;
    }
  p.haun_stage = HaunStage(out.leaves, main_stem);
  if (out.leaves.empty()) out.notes.push_back("no leaf was found: is this one plant, with its base at the origin?");
  if (s.organs.size() <= 1) out.notes.push_back("the cloud holds one organ only");
  return out;
}

}  // namespace phenorig::traits
