#include "photo_consistency.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <unordered_map>

#include "patch_agreement.hpp"
#include "silhouette.hpp"
#include "util/parallel.hpp"
#include "voxel_surface.hpp"

namespace phenorig::recon {
namespace {

// The mean NCC between the reference and its partners of a patch centred at x (table frame), the
// best of three orientations; -1 when a view cannot judge it.
double Agreement(const Eigen::Vector3d& x, double depth, const Eigen::Vector3d& hull_normal, size_t ref,
                 const std::vector<size_t>& partners, const PatchViews& pv, const PhotoConsistencyOptions& o, PatchScratch& s) {
  const ViewGeometry& g = pv.geometry[ref];
  const double pixel_m = depth / pv.views[ref].camera.fx;
  const Eigen::Vector3d ex = g.rotation.row(0).transpose(), ey = g.rotation.row(1).transpose();
  const Eigen::Vector3d to_camera = (g.centre - x).normalized();
  // Level: stretched so that the patch still spans (2r+1) pixels each way in the reference.
  const double level_stretch = 1 / std::sqrt(std::max(0.25, std::abs(to_camera.z())));
  // Tangent to the hull where the ray entered it: where the hull is tight (a stem, a leaf's edge,
  // any convex side) that is the surface's own plane.
  const Eigen::Vector3d t1 = hull_normal.unitOrthogonal(), t2 = hull_normal.cross(t1);
  const double hull_stretch = 1 / std::sqrt(std::max(0.25, std::abs(to_camera.dot(hull_normal))));
  const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 3> planes = {
      {{ex * pixel_m, ey * pixel_m},
       {Eigen::Vector3d(ex.x(), ex.y(), 0).normalized() * pixel_m * level_stretch,
        Eigen::Vector3d(-ex.y(), ex.x(), 0).normalized() * pixel_m * level_stretch},
       {t1 * pixel_m * hull_stretch, t2 * pixel_m * hull_stretch}}};
  double best = -1;
  for (const auto& [a, b] : planes) best = std::max(best, PlaneAgreement(x, a, b, o.patch_radius_px, ref, partners, pv, s));
  return best;
}

// Each cell's connected component (26-neighbours) and the components' sizes.
std::vector<uint32_t> Components(const VoxelSet& voxels, std::vector<size_t>* sizes) {
  std::unordered_map<uint64_t, uint32_t> index;
  index.reserve(voxels.cells.size() * 2);
  for (size_t c = 0; c < voxels.cells.size(); ++c) index.emplace(CellKey(voxels.cells[c]), static_cast<uint32_t>(c));
  constexpr uint32_t kNone = ~0u;
  std::vector<uint32_t> label(voxels.cells.size(), kNone);
  sizes->clear();
  std::vector<uint32_t> stack;
  for (size_t seed = 0; seed < voxels.cells.size(); ++seed) {
    if (label[seed] != kNone) continue;
    const auto id = static_cast<uint32_t>(sizes->size());
    sizes->push_back(0);
    label[seed] = id;
    stack.assign(1, static_cast<uint32_t>(seed));
    while (!stack.empty()) {
      const uint32_t c = stack.back();
      stack.pop_back();
      ++(*sizes)[id];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = index.find(CellKey(voxels.cells[c] + Eigen::Vector3i(dx, dy, dz)));
            if (it != index.end() && label[it->second] == kNone) label[it->second] = id, stack.push_back(it->second);
          }
    }
  }
  return label;
}

}  // namespace

void RefineByPhotoConsistency(const std::vector<CarveView>& views, const PhotoConsistencyOptions& o, double only_above_z_m,
                              VoxelSet& voxels, PhotoConsistencyStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n_views = views.size();
  PhotoConsistencyStats s;
  if (voxels.cells.empty() || n_views < 3) {
    s.skipped = "fewer than 3 views or nothing carved";
    if (stats != nullptr) *stats = s;
    return;
  }
  // The pixel's footprint at the carved volume's middle, the median over the views.
  Eigen::Vector3d middle = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& c : voxels.cells) middle += voxels.Centre(c);
  middle /= static_cast<double>(voxels.cells.size());
  std::vector<double> footprint;
  for (const CarveView& v : views) footprint.push_back((v.table_to_camera * middle).z() / v.camera.fx);
  std::nth_element(footprint.begin(), footprint.begin() + footprint.size() / 2, footprint.end());
  if (const double pixel_m = footprint[footprint.size() / 2]; !(pixel_m <= o.max_pixel_m)) {
    char why[160];
    std::snprintf(why, sizeof why, "pixels of %.2f mm at the plant are coarser than %.2f mm: its texture is not resolved",
                  1000 * pixel_m, 1000 * o.max_pixel_m);
    s.skipped = why;
    if (stats != nullptr) *stats = s;
    return;
  }
  const PreparedViews prepared = PrepareViews(views, o.high_pass_sigma_px);
  const std::vector<ViewGeometry>& geometry = prepared.geometry;
  const PatchViews pv{views, prepared.grey, geometry, o.texture_min_grey};
  const std::vector<std::vector<size_t>> partners = Partners(geometry, o.partner_angle_deg);
  const double size = voxels.size;
  // The hull's components before carving, to tell the crumbs carving leaves from small parts.
  std::vector<size_t> sizes_before;
  const std::vector<uint32_t> label_before = Components(voxels, &sizes_before);
  std::unordered_map<uint64_t, uint32_t> component_before;
  component_before.reserve(voxels.cells.size() * 2);
  for (size_t c = 0; c < voxels.cells.size(); ++c) component_before.emplace(CellKey(voxels.cells[c]), label_before[c]);

  for (int pass = 0; pass < o.passes; ++pass) {
    const std::vector<SurfaceCell> surface = FindSurface(voxels);
    std::vector<Eigen::Vector3d> centres(surface.size());
    std::vector<Eigen::Vector3f> cell_normal(voxels.cells.size(), Eigen::Vector3f::Zero());
    for (size_t i = 0; i < surface.size(); ++i) {
      centres[i] = voxels.Centre(voxels.cells[surface[i].index]);
      cell_normal[surface[i].index] = surface[i].normal;
    }
    std::unordered_map<uint64_t, uint32_t> index;
    index.reserve(voxels.cells.size() * 2);
    for (size_t c = 0; c < voxels.cells.size(); ++c) index.emplace(CellKey(voxels.cells[c]), static_cast<uint32_t>(c));
    auto cell_at = [&](const Eigen::Vector3d& p) -> int64_t {
      const Eigen::Vector3i c = ((p - voxels.corner) / size).array().floor().cast<int>();
      const auto it = index.find(CellKey(c));
      return it == index.end() ? int64_t{-1} : static_cast<int64_t>(it->second);
    };

    std::vector<uint16_t> votes(voxels.cells.size(), 0);
    std::mutex merge;
    ParallelDynamic(n_views, 1, [&](size_t b, size_t e) {
      std::vector<uint8_t> through(voxels.cells.size(), 0);  // this view saw through the voxel
      PatchScratch scratch;
      std::vector<std::pair<double, double>> along;  // depth, agreement
      size_t rays = 0, carving = 0;
      for (size_t ref = b; ref < e; ++ref) {
        if (partners[ref].size() < 2) continue;
        const CarveView& view = views[ref];
        const ViewGeometry& g = geometry[ref];
        std::vector<Projected> unused;
        const cv::Mat zbuf = DepthBuffer(view, centres, size, &unused);
        for (int v = 0; v < view.camera.height; v += o.pixel_step) {
          for (int u = 0; u < view.camera.width; u += o.pixel_step) {
            if (view.classes.at<uint8_t>(v, u) != kPlant) continue;
            const double entry = zbuf.at<float>(v, u) - 0.5 * size;
            if (entry > 1e8) continue;
            ++rays;
            const Eigen::Vector3d ray((u - view.camera.cx) / view.camera.fx, (v - view.camera.cy) / view.camera.fy, 1);
            auto at = [&](double depth) -> Eigen::Vector3d { return g.rotation.transpose() * (ray * depth - g.translation); };
            const int64_t entry_cell = cell_at(at(entry + 0.5 * size));
            const Eigen::Vector3d hull_normal =
                entry_cell >= 0 && cell_normal[static_cast<size_t>(entry_cell)].squaredNorm() > 0
                    ? Eigen::Vector3d(cell_normal[static_cast<size_t>(entry_cell)].cast<double>())
                    : Eigen::Vector3d(-(g.rotation.transpose() * ray).normalized());
            // Coarse steps from the hull's surface inwards (a voxel's gap allowed): the first depth
            // where the views agree is the surface. Half a voxel, or a pixel's width at that depth
            // if more: finer steps resolve nothing more and give the lens more chances to agree
            // by chance (at 1 mm voxels and 0.97 mm pixels, half as many rays carved).
            double best = -1, best_depth = entry;
            int outside = 0;
            along.clear();
            const double step = std::max(0.5 * size, entry / view.camera.fx);
            for (double d = entry; d < entry + o.search_depth_m; d += step) {
              if (cell_at(at(d)) < 0) {
                if (++outside > 2) break;
                continue;
              }
              outside = 0;
              const double a = Agreement(at(d), d, hull_normal, ref, partners[ref], pv, o, scratch);
              along.emplace_back(d, a);
              if (a > best) best = a, best_depth = d;
              if (a >= o.ncc_min) break;  // the first depth that agrees: deeper ones may agree by chance
            }
            if (best < o.ncc_min) continue;
            // Fine: a tenth of a voxel either side.
            for (double d = best_depth - 0.4 * size; d <= best_depth + 0.4 * size; d += 0.1 * size) {
              const double a = Agreement(at(d), d, hull_normal, ref, partners[ref], pv, o, scratch);
              if (a > best) best = a, best_depth = d;
            }
            // The surface is no nearer than the first depth that agrees almost as well: where the
            // texture is too fine for the views to resolve, agreement is high over a broad range
            // of depths, and the ray then carves only in front of all of it.
            for (const auto& [d, a] : along)
              if (a >= best - o.peak_tolerance) {
                best_depth = std::min(best_depth, d);
                break;
              }
            // The surface must look the same from each partner as reference, with its own partners:
            // a real surface does, a chance agreement of three views inside a solid does not.
            bool confirmed = true;
            for (size_t p : partners[ref]) {
              if (!confirmed || partners[p].size() < 2) continue;
              const Eigen::Vector3d x = at(best_depth);
              const double depth_p = (geometry[p].rotation * x + geometry[p].translation).z();
              confirmed = Agreement(x, depth_p, hull_normal, p, partners[p], pv, o, scratch) >=
                          o.ncc_min - o.cross_check_tolerance;
            }
            if (!confirmed) continue;
            // The views must have judged the space they say is empty: most depths crossed.
            size_t crossed = 0, judged = 0;
            for (const auto& [d, a] : along)
              if (d < best_depth - size) ++crossed, judged += a > -0.5;
            if (judged * 2 < crossed) continue;
            // The surface is at best_depth: the hull in front of it, more than a voxel in front
            // (the voxel that holds the surface stays), is empty.
            if (best_depth - entry <= size) continue;
            ++carving;
            // The ray stands for the pixels between it and the next rays: across it, the voxels
            // within half the rays' spacing go too (none beside it when voxels are as wide as that).
            const Eigen::Vector3d axis = (g.rotation.transpose() * ray).normalized();
            const Eigen::Vector3d across1 = axis.unitOrthogonal(), across2 = axis.cross(across1);
            const double half_spacing = 0.5 * o.pixel_step * best_depth / view.camera.fx;
            const int reach = static_cast<int>(half_spacing / size);
            for (double d = entry; d < best_depth - size; d += 0.25 * size) {
              const Eigen::Vector3d centre = at(d);
              for (int i = -reach; i <= reach; ++i)
                for (int j = -reach; j <= reach; ++j) {
                  if (std::hypot(i, j) * size > half_spacing) continue;
                  const Eigen::Vector3d p = centre + size * (i * across1 + j * across2);
                  if (const int64_t c = p.z() > only_above_z_m ? cell_at(p) : -1; c >= 0) through[static_cast<size_t>(c)] = 1;
                }
            }
          }
        }
        // A vote per view, however many of its rays crossed the voxel: rays of one view share
        // their images' noise, so only separate views make separate evidence.
        std::lock_guard<std::mutex> lock(merge);
        for (size_t c = 0; c < votes.size(); ++c) votes[c] = static_cast<uint16_t>(votes[c] + through[c]);
        std::fill(through.begin(), through.end(), 0);
      }
      std::lock_guard<std::mutex> lock(merge);
      s.rays += rays;
      s.rays_carving += carving;
    });

    std::vector<Eigen::Vector3i> kept;
    kept.reserve(voxels.cells.size());
    for (size_t c = 0; c < voxels.cells.size(); ++c)
      if (votes[c] < o.min_votes) kept.push_back(voxels.cells[c]);
    const size_t removed = voxels.cells.size() - kept.size();
    voxels.cells.swap(kept);
    s.passes = pass + 1;
    s.removed += removed;
    if (removed == 0) break;
  }
  // Crumbs: a few voxels that carving cut off from the part they belonged to (a lens's last
  // voxel that no ray happened to cross) float above the leaf and would set the plant's height.
  // A small component that was small before carving too (a detached leaf tip) stays.
  std::vector<size_t> sizes_after;
  const std::vector<uint32_t> label_after = Components(voxels, &sizes_after);
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(voxels.cells.size());
  for (size_t c = 0; c < voxels.cells.size(); ++c) {
    const size_t now = sizes_after[label_after[c]];
    const size_t before = sizes_before[component_before.at(CellKey(voxels.cells[c]))];
    if (now <= static_cast<size_t>(o.max_crumb_voxels) && before > 4 * now) ++s.crumbs_removed;
    else kept.push_back(voxels.cells[c]);
  }
  voxels.cells.swap(kept);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats != nullptr) *stats = s;
}

}  // namespace phenorig::recon
