#include "organ_segmentation.hpp"

#include <Eigen/Eigenvalues>

#include "leaflets.hpp"
#include "traits/filter/kdtree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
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

// A tiller rises at least 60 degrees over the plant's base (a petiole at about 45): it leans
// at most 30 degrees, and a trace heading 35 degrees off the vertical has left it.
constexpr double kTillerLean = M_PI / 6, kTillerMostLean = 35 * M_PI / 180;

class Segmenter {
 public:
  Segmenter(const OrganOptions& o, OrganSegmentation& out) : o_(o), t_(out.tree), out_(out), node_index_(out.graph.nodes) {
    owner_.assign(t_.slices.size(), -1);
    z_base_ = t_.slices[t_.root].centroid.z();
  }

  void Run() {
    AddStem(TraceStem(t_.root), false);
    // Tillers: culms that part from a stem in the crown and stand steeply over the plant's base
    // (at least 60 degrees; a petiole rises at about 45) for 3 cm or more. A tiller's own
    // tillers (culms that part from it higher in the crown) are looked for in turn.
    const Eigen::Vector3d base = t_.slices[t_.root].centroid;
    for (size_t st = 0; st < out_.organs.size(); ++st) {
      const std::vector<int> chain = out_.organs[st].slices;
      for (int k : chain) {
        if (!InCrown(k)) break;
        for (int c : t_.slices[k].children) {
          if (owner_[c] >= 0) continue;
          const StemTrace tiller = TraceStem(c);
          const Eigen::Vector3d rise = tiller.axis.back() - base;
          if (tiller.axis.back().z() - tiller.axis.front().z() >= 0.03 && rise.z() > rise.norm() * std::cos(kTillerLean)) AddStem(tiller, true);
        }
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

  // A stem's slices from the base up, with where its axis crosses each.
  struct StemTrace {
    std::vector<int> chain;
    std::vector<Eigen::Vector3d> axis;
    std::vector<char> sure;  // the axis point is a tube's centroid or on the axis's line
    void Truncate(size_t n) {
      chain.resize(n);
      axis.resize(n);
      sure.resize(n);
    }
  };

  // The direction the axis is heading: over its last 2 cm, or from the plant's base while it is
  // shorter (a culm leaves the crown in line with the base; the crown's slices lean to the side).
  Eigen::Vector3d Heading(const StemTrace& s) const {
    const Eigen::Vector3d& top = s.axis.back();
    Eigen::Vector3d from = t_.slices[t_.root].centroid;
    const double top_geodesic = t_.slices[s.chain.back()].geodesic_m;
    for (size_t i = s.chain.size(); i-- > 0;)
      if (top_geodesic - t_.slices[s.chain[i]].geodesic_m >= 0.02) {
        from = s.axis[i];
        break;
      }
    const Eigen::Vector3d d = top - from;
    return d.norm() > 1e-9 ? d.normalized() : Eigen::Vector3d::UnitZ();
  }

  // Where the axis (the line through `from` along `dir`) crosses slice k: the centroid of the
  // slice's nodes within thin_radius_m of it, where they are a round section (a culm's), not a
  // line (a leaf blade's). Where a leaf leaves a culm at a narrow angle, the two share their level
  // sets for centimetres; the culm goes on along its own line through them.
  bool AxisCore(int k, const Eigen::Vector3d& from, const Eigen::Vector3d& dir, Eigen::Vector3d* core) const {
    std::vector<Eigen::Vector3d> offsets;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (uint32_t node : t_.slices[k].nodes) {
      const Eigen::Vector3d p = out_.graph.nodes[node].cast<double>();
      Eigen::Vector3d d = p - from;
      d -= d.dot(dir) * dir;
      if (d.norm() <= o_.thin_radius_m) sum += p, offsets.push_back(d);
    }
    if (offsets.empty()) return false;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& d : offsets) mean += d;
    mean /= static_cast<double>(offsets.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double extent = 0;
    for (const Eigen::Vector3d& d : offsets) cov += (d - mean) * (d - mean).transpose(), extent = std::max(extent, (d - mean).norm());
    if (offsets.size() >= 3) {
      // The section lies across dir: its two spreads are the covariance's two largest eigenvalues.
      const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues();
      if (l(2) <= 0 || std::sqrt(std::max(0.0, l(1)) / l(2)) < o_.min_roundness) return false;
    } else if (extent > o_.thin_radius_m / 2) {
      return false;  // one or two cells: round only if they lie together
    }
    *core = sum / static_cast<double>(offsets.size());
    return true;
  }

  // The slice the axis runs into just ahead, wherever the level-set tree has put it: where a
  // leaf touches a culm, the culm's level sets above may be reached through the leaf (a shorter
  // way round), so they are not the children of the culm's own slices below.
  int AlongTheAxis(const StemTrace& s, const Eigen::Vector3d& heading, Eigen::Vector3d* core) const {
    std::vector<uint32_t> near;
    for (double ahead = o_.slice_m; ahead <= o_.junction_m; ahead += o_.slice_m) {
      const Eigen::Vector3d q = s.axis.back() + ahead * heading;
      node_index_.Radius(q.cast<float>(), static_cast<float>(o_.thin_radius_m), near);
      std::vector<int> tried;
      for (uint32_t n : near) {
        const int k = t_.slice_of_node[n];
        if (k < 0 || owner_[k] >= 0 || std::find(tried.begin(), tried.end(), k) != tried.end() ||
            std::find(s.chain.begin(), s.chain.end(), k) != s.chain.end())
          continue;
        tried.push_back(k);
        if (AxisCore(k, s.axis.back(), heading, core) && (*core - s.axis.back()).dot(heading) > 0) return k;
      }
    }
    return -1;
  }

  // How high the stem traced from slice k reaches, traced once per slice. The heights only
  // compare the ways on; each stem is then traced afresh, passing over what other stems took.
  double TopOf(int k) {
    auto found = top_of_.find(k);
    if (found != top_of_.end()) return found->second;
    const double top = TraceStem(k).axis.back().z();
    top_of_[k] = top;
    return top;
  }

  // A stem from `start`. In the crown, where culms part wrapped in their leaves' bases and no
  // slice is a tube, the way on is the child whose stem reaches highest (the main culm is the
  // tallest). Above it, the child the axis runs on through, else the one best aligned with the
  // heading, while it is a tube, its axis runs on through it, or it leads to a tube within
  // junction_m (where organs leave it).
  StemTrace TraceStem(int start) {
    StemTrace s{{start}, {t_.slices[start].centroid}, {Tube(start)}};
    size_t last_tube = 0;
    while (true) {
      const int k = s.chain.back();
      const Eigen::Vector3d heading = Heading(s);
      const bool crown = InCrown(k);
      // A tiller stands steeply (see Run): one that heads off to the side has run into a leaf.
      if (start != t_.root && !crown && heading.z() < std::cos(kTillerMostLean)) break;
      int best = -1;
      double best_score = crown ? -std::numeric_limits<double>::infinity() : std::cos(M_PI / 3);
      Eigen::Vector3d best_core = Eigen::Vector3d::Zero();
      bool best_on_axis = false;
      for (int c : t_.slices[k].children) {
        if (owner_[c] >= 0 || !Substantial(c)) continue;
        Eigen::Vector3d core = Eigen::Vector3d::Zero();
        const bool on_axis = !crown && AxisCore(c, s.axis.back(), heading, &core);
        // Aligned from the axis, not from the slice before (whose centroid a leaf pulls aside).
        const Eigen::Vector3d step = t_.slices[c].centroid - s.axis.back();
        const double aligned = step.norm() > 1e-9 ? step.normalized().dot(heading) : 1;
        const double score = crown ? TopOf(c) : (on_axis ? 2 : 0) + aligned;
        if (score > best_score) best_score = score, best = c, best_core = core, best_on_axis = on_axis;
      }
      if (best < 0 && !crown) best = AlongTheAxis(s, heading, &best_core), best_on_axis = best >= 0;
      if (best < 0) break;
      s.chain.push_back(best);
      s.axis.push_back(Tube(best) || !best_on_axis ? t_.slices[best].centroid : best_core);
      s.sure.push_back(Tube(best) || best_on_axis);
      if (Tube(best) || InCrown(best) || best_on_axis) last_tube = s.chain.size() - 1;
      if (t_.slices[best].geodesic_m - t_.slices[s.chain[last_tube]].geodesic_m > o_.junction_m) break;
    }
    s.Truncate(last_tube + 1);
    TrimTop(s);
    return s;
  }

  // At the apex the chain may run on into the top petiole: its last part is cut where it turns
  // more than 35 degrees off the direction the stem kept below (over 1 cm at a time).
  void TrimTop(StemTrace& s) const {
    const size_t step = std::max<size_t>(2, static_cast<size_t>(0.01 / o_.slice_m));
    if (s.chain.size() < 3 * step) return;
    auto at = [&](size_t i) { return s.axis[i]; };
    const Eigen::Vector3d axis = (at(s.chain.size() / 2) - at(0)).normalized();
    for (size_t i = s.chain.size() / 2 + step; i < s.chain.size(); ++i) {
      const Eigen::Vector3d d = at(i) - at(i - step);
      if (d.norm() > 1e-9 && d.normalized().dot(axis) < std::cos(35 * M_PI / 180)) {
        s.Truncate(i - step + 1);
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

  int AddStem(const StemTrace& s, bool tiller) {
    const int id = NewOrgan(OrganClass::kStem, -1, s.axis.front());
    out_.organs[id].tiller = tiller;
    // A tiller's culm runs down through the crown, where no cloud parts it from the others, to
    // the plant's base.
    if (tiller || !s.sure.front()) out_.organs[id].axis.push_back(t_.slices[t_.root].centroid);
    for (size_t i = 0; i < s.chain.size(); ++i) {
      Own(s.chain[i], id);
      if (s.sure[i]) axis_of_[s.chain[i]] = s.axis[i], out_.organs[id].axis.push_back(s.axis[i]);
    }
    return id;
  }

  // The stem's axis beside one of its slices: where the trace found it, else between the nearest
  // slices where it did (a slice where an organ leaves has its centroid pulled towards the organ).
  Eigen::Vector3d AxisPoint(int stem, int slice) const {
    if (auto sure = axis_of_.find(slice); sure != axis_of_.end()) return sure->second;
    const std::vector<int>& chain = out_.organs[stem].slices;
    const auto at = std::find(chain.begin(), chain.end(), slice) - chain.begin();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (auto k = at - 1; k >= 0; --k)
      if (auto sure = axis_of_.find(chain[k]); sure != axis_of_.end()) {
        sum += sure->second, ++n;
        break;
      }
    for (auto k = at + 1; k < static_cast<long>(chain.size()); ++k)
      if (auto sure = axis_of_.find(chain[k]); sure != axis_of_.end()) {
        sum += sure->second, ++n;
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
  KdTree node_index_;           // of the graph's nodes
  std::vector<int> owner_;      // organ of each slice
  std::map<int, double> top_of_;              // TopOf
  std::map<int, Eigen::Vector3d> axis_of_;    // a stem slice's axis point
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

// The nearest point of a stem's axis (the polyline of its axis points) to p.
Eigen::Vector3d NearestOnAxis(const OrganRecord& stem, const Eigen::Vector3d& p, double* distance) {
  *distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = stem.axis.front();
  for (size_t i = 1; i < stem.axis.size(); ++i) {
    const Eigen::Vector3d a = stem.axis[i - 1], ab = stem.axis[i] - a;
    const double u = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0;
    const Eigen::Vector3d foot = a + u * ab;
    if ((p - foot).norm() < *distance) *distance = (p - foot).norm(), best = foot;
  }
  if (stem.axis.size() == 1) *distance = (p - best).norm();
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
    r.insertion = NearestOnAxis(stem, b, &best);
    if (count > 0 && (ahead / count - b).norm() > 1e-6) {
      const Eigen::Vector3d back = (b - ahead / count).normalized();
      for (double t = 0.0005; t <= 0.02; t += 0.0005) {
        double d = 0;
        const Eigen::Vector3d foot = NearestOnAxis(stem, b + t * back, &d);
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
  // A wheat culm, 2-4 mm across, runs beside its leaves' blades for centimetres: cells grown with
  // a sparse cloud's spacing join the two (leaf F 0.95 against 0.97 on plants at 1 mm spacing).
  if (species == "wheat") o.scale_to_spacing = 0;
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
