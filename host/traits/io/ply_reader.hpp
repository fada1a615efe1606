// Our own PLY reader for every PLY a scanner, a reconstruction or a mesh tool writes: ASCII and
// binary of either byte order, the vertex element anywhere among the others, list properties
// (faces) in any element. The whole body is checked against the header, element by element:
// a count is compared with the bytes left before anything is allocated, a truncated element
// after the vertices is named, and bytes beyond the last element are refused, so a file is read
// exactly as its header says or not at all. (PCL's reader is not safe on untrusted input.)
#pragma once
#include <string>
#include <string_view>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// `bytes` is the whole file; messages name it `name`.
Result<Cloud> ParsePly(const std::string& name, std::string_view bytes);

}  // namespace phenorig::traits
