#include "poisson_leaf_mesh.hpp"

#include <fcntl.h>
#include <pcl/point_types.h>
#include <pcl/surface/poisson.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <queue>

#include "traits/filter/kdtree.hpp"
#include "traits/filter/local_plane.hpp"

namespace phenorig::traits {
namespace {

// Normals from each point's k nearest, turned to agree along the neighbour graph (a breadth-first
// walk from the point that faces most nearly up, after Hoppe et al. 1992): a leaf's blade curls
// and twists, so no one direction orients it, but neighbours on a sheet face the same way.
std::vector<Eigen::Vector3f> OrientedNormals(const std::vector<Eigen::Vector3f>& points, const KdTree& tree, int k) {
  const size_t n = points.size();
  std::vector<Eigen::Vector3f> normal(n, Eigen::Vector3f::UnitZ());
  std::vector<std::vector<uint32_t>> near(n);
  std::vector<uint32_t> idx(k);
  std::vector<float> d2(k);
  for (size_t i = 0; i < n; ++i) {
    const size_t found = tree.Knn(points[i], k, idx.data(), d2.data());
    near[i].assign(idx.begin(), idx.begin() + found);
    if (found >= 3) normal[i] = SpreadOf(points, idx.data(), found).axes.col(0).cast<float>().normalized();
  }
  std::vector<bool> seen(n, false), turned(n, false);
  for (size_t start_guess = 0; start_guess < n; ++start_guess) {
    if (seen[start_guess]) continue;
    // Each piece the neighbour graph leaves apart starts from its own most upward-facing point.
    size_t start = start_guess;
    std::vector<uint32_t> piece{static_cast<uint32_t>(start_guess)};
    seen[start_guess] = true;
    for (size_t at = 0; at < piece.size(); ++at)
      for (uint32_t j : near[piece[at]])
        if (!seen[j]) seen[j] = true, piece.push_back(j);
    for (uint32_t i : piece)
      if (std::abs(normal[i].z()) > std::abs(normal[start].z())) start = i;
    if (normal[start].z() < 0) normal[start] = -normal[start];
    std::queue<uint32_t> todo;
    todo.push(static_cast<uint32_t>(start));
    turned[start] = true;
    while (!todo.empty()) {
      const uint32_t i = todo.front();
      todo.pop();
      for (uint32_t j : near[i]) {
        if (turned[j]) continue;
        if (normal[j].dot(normal[i]) < 0) normal[j] = -normal[j];
        turned[j] = true;
        todo.push(j);
      }
    }
  }
  return normal;
}

// Whether points lie all round q on their sheet: no gap of half a turn or more between the
// directions to its neighbours (within `reach`), seen along the sheet's normal. Poisson's surface
// runs on in the leaf's plane past its edge, where every neighbour lies on the one side.
bool Surrounded(const Eigen::Vector3f& q, const Eigen::Vector3f& normal, const std::vector<Eigen::Vector3f>& points, const uint32_t* idx,
                const float* d2, size_t found, float reach) {
  const Eigen::Vector3f u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<float> angle;
  for (size_t j = 0; j < found; ++j) {
    if (d2[j] > reach * reach * 4) break;
    const Eigen::Vector3f d = points[idx[j]] - q;
    if (d.squaredNorm() == 0) continue;
    angle.push_back(std::atan2(d.dot(v), d.dot(u)));
  }
  if (angle.size() < 3) return false;
  std::sort(angle.begin(), angle.end());
  float widest = angle.front() + 2 * static_cast<float>(M_PI) - angle.back();
  for (size_t j = 1; j < angle.size(); ++j) widest = std::max(widest, angle[j] - angle[j - 1]);
  return widest < static_cast<float>(M_PI);
}

// PCL's Poisson code prints a line to standard output now and then ("Vertex pair not in list"),
// where our commands write their JSON. While any reconstruction runs, standard output goes to
// /dev/null; it is flushed first, so nothing written before is lost, and the first to start and
// the last to finish switch it over and back, so reconstructions in parallel still run together.
class StdoutSilenced {
 public:
  StdoutSilenced() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (users_++ > 0) return;
    std::fflush(stdout);
    saved_ = dup(STDOUT_FILENO);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) dup2(null, STDOUT_FILENO);
    if (null >= 0) close(null);
  }
  ~StdoutSilenced() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--users_ > 0) return;
    std::fflush(stdout);
    if (saved_ >= 0) dup2(saved_, STDOUT_FILENO), close(saved_);
    saved_ = -1;
  }
  StdoutSilenced(const StdoutSilenced&) = delete;
  StdoutSilenced& operator=(const StdoutSilenced&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int users_ = 0;
  static inline int saved_ = -1;
};

}  // namespace

Result<LeafMesh> PoissonLeafMesh(const std::vector<Eigen::Vector3f>& points, const PoissonLeafOptions& options) {
  if (points.size() < options.min_points)
    return Fail(ErrorCode::kInvalidArgument, "a leaf of " + std::to_string(points.size()) + " points is too sparse to mesh (at least " +
                                                 std::to_string(options.min_points) + ")");
  const double spacing = MedianNeighbourSpacing(points);
  if (!(spacing > 0)) return Fail(ErrorCode::kInvalidArgument, "a leaf whose points all coincide cannot be meshed");
  const KdTree tree(points);
  const std::vector<Eigen::Vector3f> normal = OrientedNormals(points, tree, options.normal_neighbours);

  Eigen::Vector3f low = points[0], high = points[0];
  for (const auto& p : points) low = low.cwiseMin(p), high = high.cwiseMax(p);
  const double extent = (high - low).maxCoeff();
  const float scale = 1.1f;  // PCL's bounding cube over the points' box
  LeafMesh mesh;
  mesh.depth = std::clamp(static_cast<int>(std::ceil(std::log2(extent * scale / (options.cell_spacings * spacing)))), 4, options.max_depth);

  pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    auto& q = (*cloud)[i];
    q.x = points[i].x(), q.y = points[i].y(), q.z = points[i].z();
    q.normal_x = normal[i].x(), q.normal_y = normal[i].y(), q.normal_z = normal[i].z();
  }
  pcl::Poisson<pcl::PointNormal> poisson;
  poisson.setDepth(mesh.depth);
  poisson.setScale(scale);
  // PCL's default refines the whole cube to depth 5 (32,768 cells) however small the leaf: most of
  // the time for a leaf of a few hundred points. The leaf's own cells set the depth here.
  poisson.setMinDepth(std::min(3, mesh.depth));
  poisson.setSamplesPerNode(options.samples_per_node);
  poisson.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointNormal> surface;
  std::vector<pcl::Vertices> polygons;
  {
    const StdoutSilenced quiet;
    poisson.reconstruct(surface, polygons);
  }
  if (polygons.empty()) return Fail(ErrorCode::kInvalidArgument, "Poisson reconstruction gave no surface for a leaf of " + std::to_string(points.size()) + " points");

  mesh.vertices.reserve(surface.size());
  for (const auto& v : surface) mesh.vertices.emplace_back(v.x, v.y, v.z);
  const float reach = static_cast<float>(options.trim_spacings * spacing);
  std::vector<uint32_t> idx(options.surround_neighbours);
  std::vector<float> d2(options.surround_neighbours);
  for (const auto& poly : polygons) {
    if (poly.vertices.size() < 3) continue;
    // A polygon with more corners is a fan about its first.
    for (size_t c = 1; c + 1 < poly.vertices.size(); ++c) {
      const std::array<uint32_t, 3> t{static_cast<uint32_t>(poly.vertices[0]), static_cast<uint32_t>(poly.vertices[c]),
                                      static_cast<uint32_t>(poly.vertices[c + 1])};
      const Eigen::Vector3f a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], e = mesh.vertices[t[2]];
      const Eigen::Vector3f centre = (a + b + e) / 3;
      const size_t found = tree.Knn(centre, idx.size(), idx.data(), d2.data());
      if (found == 0 || d2[0] > reach * reach || !Surrounded(centre, normal[idx[0]], points, idx.data(), d2.data(), found, reach)) continue;
      mesh.triangles.push_back(t);
      mesh.area_m2 += 0.5 * static_cast<double>((b - a).cross(e - a).norm());
    }
  }
  // The kept mesh ends at the outermost points; the edge they sample lies beyond them.
  std::map<std::pair<uint32_t, uint32_t>, int> edge_uses;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edge_uses[std::minmax(t[k], t[(k + 1) % 3])];
  for (const auto& [edge, uses] : edge_uses)
    if (uses == 1) mesh.perimeter_m += static_cast<double>((mesh.vertices[edge.first] - mesh.vertices[edge.second]).norm());
  mesh.spacing_m = spacing;
  mesh.area_m2 += mesh.perimeter_m * options.edge_spacings * spacing;
  return mesh;
}

Result<LeafMesh> PoissonLeafMesh(const std::vector<Eigen::Vector3f>& xyz, const std::vector<uint32_t>& indices,
                                 const PoissonLeafOptions& options) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(indices.size());
  for (uint32_t i : indices) points.push_back(xyz[i]);
  return PoissonLeafMesh(points, options);
}

}  // namespace phenorig::traits
