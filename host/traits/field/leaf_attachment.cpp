#include "leaf_attachment.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace phenorig::traits {

namespace {

// Surfaces join neighbours whose normals are within 14 degrees and that lie in each other's
// plane (within kSurfaceOffPlaneM of it): a leaf curves far less over a few millimetres, while a
// neighbour's leaf lying over it a few millimetres up is parallel but off the plane.
constexpr float kSurfaceCos = 0.97f;
constexpr double kSurfaceOffPlaneM = 0.0015;
// A piece continues a surface whose voxels lie within this of its plane.
constexpr double kContinueOffPlaneM = 0.003;
// Lines vote for the surfaces within this of them: a stem or petiole stops being a line about
// as far from a blade it meets (growth_grid's line radius), so its last line voxels lie there.
constexpr double kVoteRadiusM = 0.011;
// A second plant whose votes reach this fraction of the winner's shares the surface.
constexpr double kShareFraction = 0.25;
// Along the lines, a step longer than the contact distance costs this many times its excess:
// a stem or petiole runs unbroken, a gap between two of them is where plants meet.
constexpr double kGapCost = 20;
// Lines are found along paths on which a step on a surface costs this many times its length.
constexpr double kSurfaceCost = 5;

double ContactDistance(const InstanceOptions& o) { return std::max(2 * o.voxel_m, 0.005); }

// Step 1: lines from the stems. The paths may cross surfaces where organs join (a stem is no
// line where a leaf leaves it), but a step on a surface costs kSurfaceCost times its length, so
// a path from a neighbour across its leaves loses to one up the plant's own stem.
void AssignLines(const GrowthGrid& g, const std::vector<PlantInstance>& plants, double contact, std::vector<int>& label) {
  std::vector<int> path_label(label);
  SettleByPaths(
      g, [&](int k, uint32_t q) { return plants[static_cast<size_t>(k)].Holds(g.centre[q]); },
      [&](uint32_t p, uint32_t q) {
        const double d = (g.centre[q] - g.centre[p]).norm();
        return d * (g.IsLine(q) ? 1 : kSurfaceCost) + kGapCost * std::max(0.0, d - contact);
      },
      path_label);
  for (uint32_t v = 0; v < g.size(); ++v)
    if (g.IsLine(v)) label[v] = path_label[v];
}

// Step 2: smooth surfaces; -1 for lines.
std::vector<int> Surfaces(const GrowthGrid& g, double contact, size_t* count) {
  std::vector<int> surface(g.size(), -1);
  const float join2 = static_cast<float>(contact * contact);
  int next = 0;
  std::vector<uint32_t> stack;
  for (uint32_t v = 0; v < g.size(); ++v) {
    if (surface[v] >= 0 || g.IsLine(v)) continue;
    surface[v] = next;
    stack.assign(1, v);
    while (!stack.empty()) {
      const uint32_t p = stack.back();
      stack.pop_back();
      for (uint32_t e = g.first[p]; e < g.first[p + 1]; ++e) {
        const uint32_t q = g.next[e];
        if (surface[q] >= 0 || g.IsLine(q) || (g.centre[q] - g.centre[p]).squaredNorm() > join2 ||
            std::abs(g.normal[p].dot(g.normal[q])) < kSurfaceCos ||
            std::abs(g.normal[p].dot(g.centre[q] - g.centre[p])) > kSurfaceOffPlaneM)
          continue;
        surface[q] = next;
        stack.push_back(q);
      }
    }
    ++next;
  }
  *count = static_cast<size_t>(next);
  return surface;
}

// The plant with the most votes; -1 with none.
int Winner(const std::map<int, double>& votes) {
  int best = -1;
  double most = 0;
  for (const auto& [k, v] : votes)
    if (v > most) most = v, best = k;
  return best;
}

}  // namespace

void AssignByAttachment(const GrowthGrid& g, const std::vector<PlantInstance>& plants, const InstanceOptions& o,
                        std::vector<int>& label, std::vector<int>& leaf, AttachmentReport* report) {
  const double contact = ContactDistance(o);
  const float contact2 = static_cast<float>(contact * contact);
  const float vote2 = static_cast<float>(kVoteRadiusM * kVoteRadiusM);
  AssignLines(g, plants, contact, label);
  size_t count = 0;
  const std::vector<int> surface = Surfaces(g, contact, &count);
  report->surfaces = count;
  std::vector<std::vector<uint32_t>> members(count);
  for (uint32_t v = 0; v < g.size(); ++v)
    if (surface[v] >= 0) members[static_cast<size_t>(surface[v])].push_back(v);
  const auto holds = [&](int k, uint32_t v) { return plants[static_cast<size_t>(k)].Holds(g.centre[v]); };

  // Step 3: each surface's votes from the lines that reach it, each by how nearly it lies in the
  // surface's plane. A plant whose line is found on both sides of the surface passes through it
  // (a stem through a neighbour's leaf) and gets no vote.
  std::vector<int> owner(count, -1), leaf_of(count, -1);
  std::vector<std::vector<int>> sharers(count);  // plants whose lines enter a surface, when several do
  const double side = std::max(o.voxel_m, 0.003);
  for (size_t s = 0; s < count; ++s) {
    struct Contact {
      double votes = 0, below = 0, above = 0;
    };
    std::map<int, Contact> contacts;
    for (uint32_t v : members[s])
      for (uint32_t e = g.first[v]; e < g.first[v + 1]; ++e) {
        const uint32_t q = g.next[e];
        if (!g.IsLine(q) || label[q] < 0 || (g.centre[q] - g.centre[v]).squaredNorm() > vote2 || !holds(label[q], v)) continue;
        Contact& c = contacts[label[q]];
        c.votes += 1 - std::abs(g.direction[q].dot(g.normal[v]));
        const double offset = g.normal[v].dot(g.centre[q] - g.centre[v]);
        c.below = std::min(c.below, offset), c.above = std::max(c.above, offset);
      }
    std::map<int, double> votes;
    for (const auto& [k, c] : contacts)
      if (!(c.below < -side && c.above > side)) votes[k] = c.votes;
    owner[s] = Winner(votes);
    if (owner[s] < 0) continue;
    ++report->attached;
    leaf_of[s] = static_cast<int>(s);
    for (const auto& [k, v] : votes)
      if (k != owner[s] && v >= kShareFraction * votes[owner[s]]) sharers[s].push_back(k);
    if (!sharers[s].empty()) sharers[s].push_back(owner[s]);
  }
  // Step 4: pieces no line enters, from the surfaces they continue smoothly (in their plane,
  // normals agreeing), until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t s = 0; s < count; ++s) {
      if (owner[s] >= 0) continue;
      std::map<int, double> votes;
      std::map<int, double> continues;  // the surfaces it continues, by contacts
      for (uint32_t v : members[s])
        for (uint32_t e = g.first[v]; e < g.first[v + 1]; ++e) {
          const uint32_t q = g.next[e];
          const int t = surface[q];
          if (t < 0 || t == static_cast<int>(s) || owner[static_cast<size_t>(t)] < 0 ||
              (g.centre[q] - g.centre[v]).squaredNorm() > contact2 || !g.NormalsAgree(v, q, o.normal_cos) ||
              std::abs(g.normal[v].dot(g.centre[q] - g.centre[v])) > kContinueOffPlaneM)
            continue;
          votes[owner[static_cast<size_t>(t)]] += 1;
          continues[t] += 1;
        }
      if ((owner[s] = Winner(votes)) < 0) continue;
      changed = true, ++report->continued;
      int best = -1;
      for (const auto& [t, n] : continues)
        if (owner[static_cast<size_t>(t)] == owner[s] && (best < 0 || n > continues[best])) best = t;
      leaf_of[s] = leaf_of[static_cast<size_t>(best)];
    }
  }
  leaf.assign(g.size(), -1);
  for (size_t s = 0; s < count; ++s)
    if (owner[s] >= 0)
      for (uint32_t v : members[s]) {
        leaf[v] = leaf_of[s];
        if (holds(owner[s], v)) label[v] = owner[s];
      }
  // A surface that several plants' lines enter (two leaves that grew through each other at a
  // shallow angle) is shared out from where each line enters it, along the surface.
  std::vector<int> shared(g.size(), -1);
  for (size_t s = 0; s < count; ++s) {
    if (sharers[s].empty()) continue;
    ++report->shared;
    for (uint32_t v : members[s]) {
      label[v] = -1;
      shared[v] = static_cast<int>(s);
      for (uint32_t e = g.first[v]; e < g.first[v + 1] && label[v] < 0; ++e) {
        const uint32_t q = g.next[e];
        if (g.IsLine(q) && label[q] >= 0 && (g.centre[q] - g.centre[v]).squaredNorm() <= contact2 &&
            std::find(sharers[s].begin(), sharers[s].end(), label[q]) != sharers[s].end() && holds(label[q], v))
          label[v] = label[q];
      }
    }
  }
  const auto shares = [&](int k, uint32_t q) {
    if (shared[q] < 0 || !holds(k, q)) return false;
    const std::vector<int>& who = sharers[static_cast<size_t>(shared[q])];
    return std::find(who.begin(), who.end(), k) != who.end();
  };
  SettleByPaths(g, shares, NormalPenaltyStep(g), label);
  // Step 5: the rest, inside the constraint of the plant that reaches it; a surface settled so
  // (a cotyledon on the stem, which the stem passes on both sides of) is a leaf of its own.
  report->settled_by_path = SettleByPaths(g, holds, NormalPenaltyStep(g), label);
  for (size_t s = 0; s < count; ++s)
    if (leaf_of[s] < 0)
      for (uint32_t v : members[s]) leaf[v] = static_cast<int>(s);
}

}  // namespace phenorig::traits
