// Our own reader for binary PLY whose first element is a fixed-size vertex record, the layout
// of nearly every scanner and reconstruction file: the file mapped (no copy), then a memcpy per field. We wrote
// it because PCL's callback-driven PLY parser takes 2-3x longer on a million points (measured
// by tools/bench/bench_filters.sh); every other PLY still goes through PCL.
#pragma once
#include <string>

#include "ply_header.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// True when ReadBinaryPly can read this file.
bool BinaryPlyFastPath(const PlyHeader& header);
// Needs x, y and z; maps colours, normals and other scalars as ReadCloud documents.
Result<Cloud> ReadBinaryPly(const std::string& path, const PlyHeader& header);

}  // namespace phenorig::traits
