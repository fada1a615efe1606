#include "mesh.hpp"

#include <fstream>

namespace phenorig::synth {

const char* OrganName(Organ o) {
  switch (o) {
    case Organ::kSoil: return "soil";
    case Organ::kPot: return "pot";
    case Organ::kStem: return "stem";
    case Organ::kPetiole: return "petiole";
    case Organ::kLeaf: return "leaf";
    case Organ::kReference: return "reference";
    case Organ::kTable: return "table";
    case Organ::kPod: return "pod";
  }
  return "?";
}

bool IsPlant(Organ o) { return o == Organ::kStem || o == Organ::kPetiole || o == Organ::kLeaf || o == Organ::kPod; }

double Mesh::FaceArea(size_t f) const {
  const auto& v = faces[f].v;
  return 0.5 * (vertices[v[1]] - vertices[v[0]]).cross(vertices[v[2]] - vertices[v[0]]).norm();
}

void Mesh::Append(const Mesh& other) {
  const auto offset = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (Face f : other.faces) {
    for (auto& i : f.v) i += offset;
    faces.push_back(f);
  }
}

std::vector<Eigen::Vector3d> Mesh::UsedVertices() const {
  std::vector<char> used(vertices.size(), 0);
  for (const Face& f : faces)
    for (uint32_t i : f.v) used[i] = 1;
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < vertices.size(); ++i)
    if (used[i]) out.push_back(vertices[i]);
  return out;
}

bool WriteMeshPly(const std::string& path, const Mesh& m) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment phenorig plant-synth\n"
      << "element vertex " << m.vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.faces.size() << "\nproperty list uchar int vertex_indices\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar organ\nproperty int instance\n"
      << "end_header\n";
  for (const auto& v : m.vertices) {
    const float p[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    out.write(reinterpret_cast<const char*>(p), sizeof p);
  }
  for (const Face& f : m.faces) {
    const uint8_t three = 3;
    out.write(reinterpret_cast<const char*>(&three), 1);
    for (uint32_t i : f.v) {
      const auto idx = static_cast<int32_t>(i);
      out.write(reinterpret_cast<const char*>(&idx), 4);
    }
    out.write(reinterpret_cast<const char*>(f.rgb.data()), 3);
    const auto organ = static_cast<uint8_t>(f.organ);
    out.write(reinterpret_cast<const char*>(&organ), 1);
    const int32_t instance = f.instance;
    out.write(reinterpret_cast<const char*>(&instance), 4);
  }
  return static_cast<bool>(out);
}

}  // namespace phenorig::synth
