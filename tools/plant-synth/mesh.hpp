// Triangle meshes of synthetic plants and their scenes, with an organ label, an instance id and
// a colour per face: what the simulated camera renders and what the ground truth is measured on.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace phenorig::synth {

enum class Organ : uint8_t { kSoil = 0, kPot = 1, kStem = 2, kPetiole = 3, kLeaf = 4, kReference = 5, kTable = 6, kPod = 7 };
const char* OrganName(Organ organ);
bool IsPlant(Organ organ);

struct Face {
  std::array<uint32_t, 3> v;
  Organ organ;
  int instance;  // leaf number (0, 1, ...) for leaves, tiller number for stems, -1 elsewhere
  std::array<uint8_t, 3> rgb;
};

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;

  double FaceArea(size_t f) const;
  // Appends other's vertices and faces.
  void Append(const Mesh& other);
  // Only the faces for which keep(face) is true (vertices are shared, not compacted).
  template <class Pred>
  Mesh Select(Pred keep) const {
    Mesh out;
    out.vertices = vertices;
    for (const Face& f : faces)
      if (keep(f)) out.faces.push_back(f);
    return out;
  }
  // The vertices some face uses.
  std::vector<Eigen::Vector3d> UsedVertices() const;
};

// Binary PLY with a face element carrying red, green, blue, organ and instance.
bool WriteMeshPly(const std::string& path, const Mesh& mesh);

}  // namespace phenorig::synth
