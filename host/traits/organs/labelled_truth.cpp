#include "labelled_truth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "traits/io/cloud_io.hpp"

namespace phenorig::traits {

namespace {

const std::vector<float>* Field(const Cloud& cloud, const char* name) {
  const auto it = cloud.scalars.find(name);
  return it == cloud.scalars.end() ? nullptr : &it->second;
}

const std::vector<double>* FaceField(const PlyFaces& faces, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const auto it = faces.scalars.find(name);
    if (it != faces.scalars.end()) return &it->second;
  }
  return nullptr;
}

std::string FieldNames(const Cloud& cloud) {
  std::string names = "x y z";
  if (cloud.has_rgb()) names += " red green blue";
  for (const auto& [n, v] : cloud.scalars) names += " " + n;
  return names;
}

// Each triangle's organ and instance; -1 where it has none. Face fields come first (they are
// what the mesh's author labelled), then face colours, then the vertices' labels or colours
// (a triangle takes the value two or three of its vertices share).
struct TriangleLabels {
  std::vector<int> organ, instance;
  std::string source;
};

template <class VertexValue>
int Majority(const std::array<uint32_t, 3>& t, VertexValue value) {
  const auto a = value(t[0]), b = value(t[1]), c = value(t[2]);
  if (a == b || a == c) return a;
  return b == c ? b : -1;
}

Result<TriangleLabels> LabelTriangles(const std::string& path, const PlyMesh& mesh) {
  const PlyFaces& f = mesh.faces;
  const size_t n = f.triangles.size();
  TriangleLabels l;
  l.organ.assign(n, -1);
  l.instance.assign(n, -1);
  const auto* face_organ = FaceField(f, {"organ"});
  const auto* face_instance = FaceField(f, {"instance", "label"});
  const auto* r = FaceField(f, {"red", "diffuse_red", "r"});
  const auto* g = FaceField(f, {"green", "diffuse_green", "g"});
  const auto* b = FaceField(f, {"blue", "diffuse_blue", "b"});
  const Cloud& v = mesh.vertices;
  const std::vector<float>* vertex_instance = Field(v, "instance");
  if (!vertex_instance) vertex_instance = Field(v, "label");
  const std::vector<float>* vertex_organ = Field(v, "organ");
  std::map<std::array<int, 3>, int> colour_ids;
  auto colour_id = [&](std::array<int, 3> c) { return colour_ids.emplace(c, static_cast<int>(colour_ids.size())).first->second; };

  if (face_instance) {
    for (size_t t = 0; t < n; ++t) {
      l.instance[t] = static_cast<int>(std::lround((*face_instance)[t]));
      if (face_organ) l.organ[t] = static_cast<int>(std::lround((*face_organ)[t]));
    }
    l.source = face_organ ? "mesh, face organ and instance" : "mesh, face labels";
    if (!face_organ) l.organ.clear();
    return l;
  }
  l.organ.clear();
  if (r && g && b) {
    for (size_t t = 0; t < n; ++t)
      l.instance[t] = colour_id({static_cast<int>((*r)[t]), static_cast<int>((*g)[t]), static_cast<int>((*b)[t])});
    l.source = "mesh, " + std::to_string(colour_ids.size()) + " face colours (one per organ)";
    return l;
  }
  if (vertex_instance) {
    if (vertex_organ) l.organ.assign(n, -1);
    for (size_t t = 0; t < n; ++t) {
      l.instance[t] = Majority(f.triangles[t], [&](uint32_t i) { return static_cast<int>(std::lround((*vertex_instance)[i])); });
      if (vertex_organ) l.organ[t] = Majority(f.triangles[t], [&](uint32_t i) { return static_cast<int>(std::lround((*vertex_organ)[i])); });
    }
    l.source = "mesh, vertex labels";
    return l;
  }
  if (v.has_rgb()) {
    std::vector<int> vertex_colour(v.size());
    for (size_t i = 0; i < v.size(); ++i) vertex_colour[i] = colour_id({v.rgb[i][0], v.rgb[i][1], v.rgb[i][2]});
    for (size_t t = 0; t < n; ++t) l.instance[t] = Majority(f.triangles[t], [&](uint32_t i) { return vertex_colour[i]; });
    l.source = "mesh, " + std::to_string(colour_ids.size()) + " vertex colours (one per organ)";
    return l;
  }
  return Fail(ErrorCode::kInvalidArgument, path + ": a mesh with no labels: neither face nor vertex colours, organ, "
                                                  "instance or label fields (vertex fields: " + FieldNames(v) + ")");
}

LabelledPoints SampleTriangles(const PlyMesh& mesh, const TriangleLabels& labels, const TruthOptions& o) {
  const auto& xyz = mesh.vertices.xyz;
  const auto& tris = mesh.faces.triangles;
  auto steps_at = [&](double spacing) {
    std::vector<int> k(tris.size());
    for (size_t t = 0; t < tris.size(); ++t) {
      const Eigen::Vector3f &a = xyz[tris[t][0]], &b = xyz[tris[t][1]], &c = xyz[tris[t][2]];
      const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      k[t] = std::max(1, static_cast<int>(std::ceil(edge / spacing)));
    }
    return k;
  };
  auto count = [](const std::vector<int>& k) {
    double total = 0;
    for (int s : k) total += 0.5 * (s + 1.0) * (s + 2.0);
    return total;
  };
  double spacing = o.mesh_spacing_m;
  std::vector<int> k = steps_at(spacing);
  while (count(k) > static_cast<double>(o.max_mesh_points) && spacing < 1.0) k = steps_at(spacing *= 1.5);

  LabelledPoints p;
  for (size_t t = 0; t < tris.size(); ++t) {
    if (labels.instance[t] < 0 && (labels.organ.empty() || labels.organ[t] < 0)) continue;
    const Eigen::Vector3f &a = xyz[tris[t][0]], &b = xyz[tris[t][1]], &c = xyz[tris[t][2]];
    for (int i = 0; i <= k[t]; ++i)
      for (int j = 0; i + j <= k[t]; ++j) {
        const float u = static_cast<float>(i) / k[t], w = static_cast<float>(j) / k[t];
        p.xyz.push_back(a + u * (b - a) + w * (c - a));
        p.instance.push_back(labels.instance[t]);
        if (!labels.organ.empty()) p.organ.push_back(labels.organ[t]);
      }
  }
  return p;
}

}  // namespace

Result<LabelledTruth> ReadLabelledTruth(const std::string& path, const TruthOptions& options) {
  const bool ply = path.size() >= 4 && [&] {
    std::string ext = path.substr(path.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".ply";
  }();
  if (ply) {
    auto mesh = ReadPlyMesh(path);
    if (!mesh) return tl::unexpected(mesh.error());
    if (!mesh->faces.triangles.empty()) {
      auto labels = LabelTriangles(path, *mesh);
      if (!labels) return tl::unexpected(labels.error());
      LabelledTruth truth{SampleTriangles(*mesh, *labels, options), labels->source};
      if (truth.points.xyz.empty()) return Fail(ErrorCode::kInvalidArgument, path + ": no face of the mesh carries a label");
      return truth;
    }
  }
  auto cloud = ReadCloud(path, {.columns = options.columns});
  if (!cloud) return tl::unexpected(cloud.error());
  const std::vector<float>* organ = Field(*cloud, "organ");
  const std::vector<float>* instance = Field(*cloud, "instance");
  if (!instance) instance = Field(*cloud, "label");
  if (!instance)
    return Fail(ErrorCode::kInvalidArgument, path + ": no 'instance' or 'label' field (fields: " + FieldNames(*cloud) + ")");
  LabelledTruth truth;
  truth.points.xyz = cloud->xyz;
  for (float v : *instance) truth.points.instance.push_back(static_cast<int>(std::lround(v)));
  if (organ)
    for (float v : *organ) truth.points.organ.push_back(static_cast<int>(std::lround(v)));
  truth.source = organ ? "cloud, organ and instance" : "cloud, one label per organ";
  return truth;
}

}  // namespace phenorig::traits
