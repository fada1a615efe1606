#include "organ_segmentation.hpp"

#include "leaflets.hpp"
#include "traits/filter/kdtree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <queue>

namespace phenorig::traits {

namespace {

struct OptionField {
  const char* name;
  double OrganOptions::*member;
  double GraphOptions::*graph_member;
};
constexpr OptionField kOptionFields[] = {
    {"node_grid_m", nullptr, &GraphOptions::node_grid_m},
    {"link_radius_m", nullptr, &GraphOptions::link_radius_m},
    {"bridge_max_m", nullptr, &GraphOptions::bridge_max_m},
    {"base_radius_m", nullptr, &GraphOptions::base_radius_m},
    {"normal_penalty", nullptr, &GraphOptions::normal_penalty},
    {"slice_m", &OrganOptions::slice_m, nullptr},
    {"tube_max_radius_m", &OrganOptions::tube_max_radius_m, nullptr},
    {"thin_radius_m", &OrganOptions::thin_radius_m, nullptr},
    {"min_roundness", &OrganOptions::min_roundness, nullptr},
    {"petiole_min_length_m", &OrganOptions::petiole_min_length_m, nullptr},
    {"leaf_min_length_m", &OrganOptions::leaf_min_length_m, nullptr},
    {"crown_height_m", &OrganOptions::crown_height_m, nullptr},
    {"split_leaflets", &OrganOptions::split_leaflets, nullptr},
    {"scale_to_spacing", &OrganOptions::scale_to_spacing, nullptr},
    {"junction_m", &OrganOptions::junction_m, nullptr},
};

double& Field(OrganOptions& o, const OptionField& f) { return f.member ? o.*f.member : o.graph.*f.graph_member; }
double Field(const OrganOptions& o, const OptionField& f) { return f.member ? o.*f.member : o.graph.*f.graph_member; }

class Segmenter {
 public:
  Segmenter(const OrganOptions& o, OrganSegmentation& out) : o_(o), t_(out.tree), out_(out) {
    owner_.assign(t_.slices.size(), -1);
    z_base_ = t_.slices[t_.root].centroid.z();
  }

  void Run() {
    const int main = AddStem(TraceStem(t_.root), false);
    // Tillers: thin chains that leave the main stem in the crown and go up steeply (at least
    // 60 degrees; a petiole rises at about 45) for 3 cm or more.
    for (size_t k = 0; k < out_.organs[main].slices.size(); ++k) {
      const Slice& s = t_.slices[out_.organs[main].slices[k]];
      if (s.centroid.z() > z_base_ + o_.crown_height_m) break;
      for (int c : s.children) {
        if (owner_[c] >= 0 || !Tube(c)) continue;
        std::vector<int> chain = TraceStem(c);
        const Slice& last = t_.slices[chain.back()];
        const Eigen::Vector3d rise = last.centroid - t_.slices[c].centroid;
        if (rise.norm() >= 0.03 && rise.z() > rise.norm() * std::sin(M_PI / 3)) AddStem(chain, true);
      }
    }
    const size_t stems = out_.organs.size();
    for (size_t st = 0; st < stems; ++st) {
      const std::vector<int> chain = out_.organs[st].slices;
      for (int k : chain)
        for (int c : t_.slices[k].children)
          if (owner_[c] < 0) Hanging(c, static_cast<int>(st), AxisPoint(static_cast<int>(st), k));
    }
  }
  const std::vector<int>& unsettled() const { return unsettled_; }

 private:
  bool Substantial(int k) const { return t_.slices[k].reach_m >= o_.leaf_min_length_m && t_.slices[k].subtree_nodes >= 8; }
  bool Tube(int k) const {
    const Slice& s = t_.slices[k];
    return s.radius_m <= o_.thin_radius_m || (s.radius_m <= o_.tube_max_radius_m && s.roundness >= o_.min_roundness);
  }
  bool InCrown(int k) const { return t_.slices[k].centroid.z() <= z_base_ + o_.crown_height_m; }

  // The direction a chain is heading: over its last few slices.
  Eigen::Vector3d Heading(const std::vector<int>& chain) const {
    if (chain.size() < 2) return Eigen::Vector3d::UnitZ();
    const size_t back = chain.size() >= 5 ? chain.size() - 5 : 0;
    const Eigen::Vector3d d = t_.slices[chain.back()].centroid - t_.slices[chain[back]].centroid;
    return d.norm() > 1e-9 ? d.normalized() : Eigen::Vector3d::UnitZ();
  }

  // A stem from `start`: at each slice the child best aligned with the heading, while it is a
  // tube, lies in the crown, or leads to a tube within junction_m (where organs leave it).
  std::vector<int> TraceStem(int start) const {
    std::vector<int> chain{start};
    size_t last_tube = 0;
    while (true) {
      const Eigen::Vector3d heading = Heading(chain);
      int best = -1;
      double best_score = std::cos(M_PI / 3);
      for (int c : t_.slices[chain.back()].children) {
        if (owner_[c] >= 0 || !Substantial(c)) continue;
        const double score = t_.slices[c].direction.dot(heading);
        if (score > best_score) best_score = score, best = c;
      }
      if (best < 0) break;
      chain.push_back(best);
      if (Tube(best) || InCrown(best)) last_tube = chain.size() - 1;
      if (t_.slices[chain.back()].geodesic_m - t_.slices[chain[last_tube]].geodesic_m > o_.junction_m) break;
    }
    chain.resize(last_tube + 1);
    TrimTop(chain);
    return chain;
  }

  // At the apex the chain may run on into the top petiole: its last part is cut where it turns
  // more than 35 degrees off the direction the stem kept below (over 1 cm at a time).
  void TrimTop(std::vector<int>& chain) const {
    const size_t step = std::max<size_t>(2, static_cast<size_t>(0.01 / o_.slice_m));
    if (chain.size() < 3 * step) return;
    auto at = [&](size_t i) { return t_.slices[chain[i]].centroid; };
    const Eigen::Vector3d axis = (at(chain.size() / 2) - at(0)).normalized();
    for (size_t i = chain.size() / 2 + step; i < chain.size(); ++i) {
      const Eigen::Vector3d d = at(i) - at(i - step);
      if (d.norm() > 1e-9 && d.normalized().dot(axis) < std::cos(35 * M_PI / 180)) {
        chain.resize(i - step + 1);
        return;
      }
    }
  }

  int NewOrgan(OrganClass organ, int stem, const Eigen::Vector3d& insertion) {
    OrganRecord r;
    r.organ = organ;
    r.instance = static_cast<int>(out_.organs.size());
    r.stem = stem < 0 ? r.instance : stem;
    r.insertion = insertion;
    r.attachment = insertion;
    out_.organs.push_back(r);
    return r.instance;
  }
  void Own(int slice, int organ) {
    owner_[slice] = organ;
    out_.organs[organ].slices.push_back(slice);
  }
  void OwnSubtree(int slice, int organ) {
    std::vector<int> stack{slice};
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      if (owner_[k] >= 0) continue;
      Own(k, organ);
      for (int c : t_.slices[k].children) stack.push_back(c);
    }
  }

  int AddStem(const std::vector<int>& chain, bool tiller) {
    const int id = NewOrgan(OrganClass::kStem, -1, t_.slices[chain.front()].centroid);
    out_.organs[id].tiller = tiller;
    for (int k : chain) Own(k, id);
    return id;
  }

  // The stem's axis beside one of its slices: between its nearest tube slices (a slice where
  // an organ leaves has its centroid pulled towards the organ).
  Eigen::Vector3d AxisPoint(int stem, int slice) const {
    const std::vector<int>& chain = out_.organs[stem].slices;
    const auto at = std::find(chain.begin(), chain.end(), slice) - chain.begin();
    if (Tube(slice)) return t_.slices[slice].centroid;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (auto k = at - 1; k >= 0; --k)
      if (Tube(chain[k])) {
        sum += t_.slices[chain[k]].centroid, ++n;
        break;
      }
    for (auto k = at + 1; k < static_cast<long>(chain.size()); ++k)
      if (Tube(chain[k])) {
        sum += t_.slices[chain[k]].centroid, ++n;
        break;
      }
    return n ? Eigen::Vector3d(sum / n) : t_.slices[slice].centroid;
  }

  // A leaf from slice `start`, or several that share a base (the leaflets of a compound leaf):
  // where the way on from `start` branches into sizeable parts, each part is a leaf, and the
  // slices before the branching go to the nearest of them (SettleJunctions).
  void AddLeaves(int start, int stem, const Eigen::Vector3d& insertion, const Eigen::Vector3d& attachment, int carrier = -1) {
    std::vector<int> shared;
    int k = start;
    std::vector<int> ways;
    while (true) {
      ways.clear();
      for (int c : t_.slices[k].children)
        if (owner_[c] < 0 && Substantial(c)) ways.push_back(c);
      if (ways.size() != 1) break;
      shared.push_back(k);
      k = ways.front();
    }
    if (ways.size() < 2) {
      const int leaf = NewOrgan(OrganClass::kLeaf, stem, insertion);
      out_.organs[leaf].attachment = attachment;
      out_.organs[leaf].carrier = carrier;
      OwnSubtree(start, leaf);
      return;
    }
    shared.push_back(k);
    const size_t first_leaf = out_.organs.size();
    for (int w : ways) AddLeaves(w, stem, insertion, attachment, carrier);
    for (int sl : shared) {
      unsettled_.push_back(sl);
      Own(sl, static_cast<int>(first_leaf));
      for (int c : t_.slices[sl].children)
        if (owner_[c] < 0) OwnSubtree(c, static_cast<int>(first_leaf));
    }
  }

  // What hangs off a stem (or a petiole) from slice `start`.
  void Hanging(int start, int stem, const Eigen::Vector3d& insertion) {
    if (!Substantial(start)) {  // a stub: part of what it leaves
      const int host = owner_[t_.slices[start].parent];
      OwnSubtree(start, host);
      return;
    }
    // The thin start: a petiole while it stays a tube with one way on.
    std::vector<int> chain;
    int k = start;
    while (Tube(k)) {
      chain.push_back(k);
      std::vector<int> ways;
      for (int c : t_.slices[k].children)
        if (Substantial(c)) ways.push_back(c);
      if (ways.size() != 1) break;
      k = ways.front();
    }
    const double length = chain.empty() ? 0 : t_.slices[chain.back()].geodesic_m - t_.slices[start].geodesic_m;
    if (chain.empty() || length < o_.petiole_min_length_m) {
      const size_t first = out_.organs.size();
      AddLeaves(start, stem, insertion, insertion);
      for (size_t i = first; i < out_.organs.size(); ++i) out_.organs[i].on_stem = true;
      return;
    }
    const int petiole = NewOrgan(OrganClass::kPetiole, stem, insertion);
    out_.organs[petiole].on_stem = true;
    for (int c : chain) Own(c, petiole);
    const int end = chain.back();
    if (k != end) {  // the chain stopped at a thick slice: the leaf, or leaflets
      AddLeaves(k, stem, insertion, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), petiole);
    } else {
      for (int c : t_.slices[end].children)
        if (owner_[c] < 0 && Substantial(c)) Hanging(c, stem, insertion);
    }
    // Stubs along the petiole are the petiole's.
    for (int c : chain)
      for (int s : t_.slices[c].children)
        if (owner_[s] < 0) OwnSubtree(s, petiole);
  }

  const OrganOptions& o_;
  const LevelSetTree& t_;
  OrganSegmentation& out_;
  std::vector<int> owner_;      // organ of each slice
  std::vector<int> unsettled_;  // slices whose nodes go to the nearest organ (shared leaf bases)
  double z_base_ = 0;
};

// Nodes of a stem's thick slices that lie off its axis belong to the organ leaving there: they
// take the organ of the nearest node of another organ, by graph distance.
void SettleJunctions(OrganSegmentation& s, const std::vector<int>& unsettled, std::vector<int>& organ_of_node, double grid_m) {
  const PlantGraph& g = s.graph;
  const std::vector<int> before = organ_of_node;
  for (int k : unsettled)
    for (uint32_t n : s.tree.slices[k].nodes) organ_of_node[n] = kUnlabelled;
  for (const OrganRecord& stem : s.organs) {
    if (stem.organ != OrganClass::kStem) continue;
    std::vector<double> radii;
    for (int k : stem.slices) radii.push_back(s.tree.slices[k].radius_m);
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    const double keep = radii[radii.size() / 2] + grid_m;
    for (size_t i = 0; i < stem.slices.size(); ++i) {
      const Slice& sl = s.tree.slices[stem.slices[i]];
      if (sl.radius_m <= keep) continue;
      // The axis: between the chain's neighbours on either side.
      const Slice& a = s.tree.slices[stem.slices[i > 0 ? i - 1 : i]];
      const Slice& b = s.tree.slices[stem.slices[i + 1 < stem.slices.size() ? i + 1 : i]];
      Eigen::Vector3d dir = b.centroid - a.centroid;
      dir = dir.norm() > 1e-9 ? dir.normalized() : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d on = (a.centroid + b.centroid) / 2;
      for (uint32_t n : sl.nodes) {
        Eigen::Vector3d d = g.nodes[n].cast<double>() - on;
        d -= d.dot(dir) * dir;
        if (d.norm() > keep) organ_of_node[n] = kUnlabelled;
      }
    }
  }
  // A junction node no organ reaches stays with the stem it was in.
  SpreadLabels(g, organ_of_node, [&](int organ) { return s.organs[organ].organ != OrganClass::kStem; }, before);
}

// The nearest point of a stem's axis (the polyline of its slices' centroids) to p.
Eigen::Vector3d NearestOnAxis(const OrganSegmentation& s, const OrganRecord& stem, const Eigen::Vector3d& p, double* distance) {
  *distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = s.tree.slices[stem.slices.front()].centroid;
  for (size_t i = 1; i < stem.slices.size(); ++i) {
    const Eigen::Vector3d a = s.tree.slices[stem.slices[i - 1]].centroid, ab = s.tree.slices[stem.slices[i]].centroid - a;
    const double u = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0;
    const Eigen::Vector3d foot = a + u * ab;
    if ((p - foot).norm() < *distance) *distance = (p - foot).norm(), best = foot;
  }
  return best;
}

// An organ on a stem leaves it where its own first centimetre, followed back from its lowest
// cell (by the graph), comes nearest the stem's axis: the junction's cells near the stem are the
// stem's, and a leaf rising along the stem before it parts from it would otherwise seem to be
// inserted higher than it is. What a petiole carries is inserted where the petiole is.
void PlaceInsertions(OrganSegmentation& s) {
  const PlantGraph& g = s.graph;
  for (OrganRecord& r : s.organs) {
    if (!r.on_stem || r.nodes.empty()) continue;
    const OrganRecord& stem = s.organs[r.stem];
    uint32_t base = r.nodes.front();
    for (uint32_t n : r.nodes)
      if (g.geodesic[n] < g.geodesic[base]) base = n;
    const Eigen::Vector3d b = g.nodes[base].cast<double>();
    Eigen::Vector3d ahead = Eigen::Vector3d::Zero();
    int count = 0;
    for (uint32_t n : r.nodes)
      if (g.geodesic[n] > g.geodesic[base] + 0.005 && g.geodesic[n] < g.geodesic[base] + 0.015) ahead += g.nodes[n].cast<double>(), ++count;
    double best = 0;
    r.insertion = NearestOnAxis(s, stem, b, &best);
    if (count > 0 && (ahead / count - b).norm() > 1e-6) {
      const Eigen::Vector3d back = (b - ahead / count).normalized();
      for (double t = 0.0005; t <= 0.02; t += 0.0005) {
        double d = 0;
        const Eigen::Vector3d foot = NearestOnAxis(s, stem, b + t * back, &d);
        if (d < best) best = d, r.insertion = foot;
      }
    }
    if (r.organ == OrganClass::kLeaf) r.attachment = r.insertion;
  }
  for (OrganRecord& r : s.organs)
    if (r.carrier >= 0) r.insertion = s.organs[r.carrier].insertion;
}

}  // namespace

OrganOptions OrganOptionsFor(const std::string& species) {
  OrganOptions o;
  if (species == "wheat" || species == "maize" || species == "sorghum") o.petiole_min_length_m = 5;
  if (species == "maize" || species == "sorghum") o.tube_max_radius_m = 0.012;
  if (species == "soybean") o.split_leaflets = 1;
  return o;
}

Result<void> OrganOptions::Set(const std::string& name, double value) {
  for (const OptionField& f : kOptionFields)
    if (name == f.name) {
      Field(*this, f) = value;
      return Check();
    }
  std::string names;
  for (const OptionField& f : kOptionFields) names += std::string(names.empty() ? "" : ", ") + f.name;
  return Fail(ErrorCode::kInvalidArgument, "unknown organ setting '" + name + "' (settings: " + names + ")");
}

Result<void> OrganOptions::Check() const {
  for (const OptionField& f : kOptionFields) {
    const double v = Field(*this, f);
    const std::string name = f.name;
    const bool ratio = name == "min_roundness" || name == "normal_penalty" || name == "split_leaflets" || name == "scale_to_spacing";
    if (!(v >= 0 && v < (ratio ? 100 : 10)) || (!ratio && v == 0))
      return Fail(ErrorCode::kInvalidArgument, std::string(f.name) + " must be " + (ratio ? "0 or more" : "a length in metres above 0") +
                                                   ", not " + std::to_string(v));
  }
  if (graph.link_radius_m <= graph.node_grid_m)
    return Fail(ErrorCode::kInvalidArgument, "link_radius_m must be above node_grid_m, or no two nodes are joined");
  return {};
}

std::vector<std::pair<std::string, double>> OrganOptions::Echo() const {
  std::vector<std::pair<std::string, double>> out;
  for (const OptionField& f : kOptionFields) out.emplace_back(f.name, Field(*this, f));
  return out;
}

Result<OrganSegmentation> SegmentOrgans(const Cloud& cloud, const OrganOptions& options) {
  if (auto ok = options.Check(); !ok) return tl::unexpected(ok.error());
  if (cloud.empty()) return Fail(ErrorCode::kInvalidArgument, "the cloud has no points: there are no organs to find");
  OrganSegmentation s;
  OrganOptions o = options;
  if (o.scale_to_spacing > 0) {
    const double spacing = MedianNeighbourSpacing(cloud.xyz);
    const double scale = std::min(kMostSpacingScale, spacing / kSpacingForSettingsM);
    if (scale > 1) {
      o.graph.node_grid_m *= scale, o.graph.link_radius_m *= scale, o.slice_m *= scale;
      char note[160];
      std::snprintf(note, sizeof note, "the points lie a median %.1f mm apart: the graph's cells, links and slices were made %.2f times as large",
                    spacing * 1000, scale);
      s.notes.push_back(note);
    }
  }
  s.graph = BuildPlantGraph(cloud, o.graph);
  s.tree = BuildLevelSetTree(s.graph, o.slice_m);
  if (!s.graph.base_note.empty()) s.notes.push_back(s.graph.base_note);
  if (!s.graph.other_bases_note.empty()) s.notes.push_back(s.graph.other_bases_note);
  Segmenter segmenter(o, s);
  segmenter.Run();

  std::vector<int> organ_of_node(s.graph.nodes.size(), -1);
  for (const OrganRecord& r : s.organs)
    for (int k : r.slices)
      for (uint32_t n : s.tree.slices[k].nodes) organ_of_node[n] = r.instance;
  SettleJunctions(s, segmenter.unsettled(), organ_of_node, o.graph.node_grid_m);
  if (o.split_leaflets > 0) SplitLeaflets(s, organ_of_node, o);
  for (uint32_t n = 0; n < organ_of_node.size(); ++n)
    if (organ_of_node[n] >= 0) s.organs[organ_of_node[n]].nodes.push_back(n);
  PlaceInsertions(s);

  s.organ_of_point.assign(cloud.size(), static_cast<int>(OrganClass::kOther));
  s.instance_of_point.assign(cloud.size(), -1);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int organ = organ_of_node[s.graph.node_of_point[i]];
    if (organ < 0) continue;
    s.organ_of_point[i] = static_cast<int>(s.organs[organ].organ);
    s.instance_of_point[i] = organ;
  }
  if (s.graph.unreached_nodes > 0)
    s.notes.push_back(std::to_string(s.graph.unreached_nodes) + " of " + std::to_string(s.graph.nodes.size()) +
                      " cells lie farther than bridge_max_m from the plant and are left as other (another plant, "
                      "debris, a reference object?)");
  return s;
}

}  // namespace phenorig::traits
