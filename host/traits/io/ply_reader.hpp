// Our own PLY reader for every PLY a scanner, a reconstruction or a mesh tool writes: ASCII and
// binary of either byte order, the vertex element anywhere among the others, list properties
// (faces) in any element. The whole body is checked against the header, element by element:
// a count is compared with the bytes left before anything is allocated, a truncated element
// after the vertices is named, and bytes beyond the last element are refused, so a file is read
// exactly as its header says or not at all. (PCL's reader is not safe on untrusted input.)
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// A mesh's faces: polygons of the 'face' element's vertex_indices (or vertex_index) list, split
// into triangles as fans, each triangle keeping its face's scalar properties (colours, labels).
struct PlyFaces {
  std::vector<std::array<uint32_t, 3>> triangles;
  std::map<std::string, std::vector<double>> scalars;  // each one per triangle
};

// `bytes` is the whole file; messages name it `name`. With `faces`, a mesh's faces are read too
// (every index checked against the vertex count); without, they are checked and skipped.
Result<Cloud> ParsePly(const std::string& name, std::string_view bytes, PlyFaces* faces = nullptr);

}  // namespace phenorig::traits
