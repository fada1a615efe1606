// Our own PCD reader (PCL's point cloud data format v0.6/v0.7: DATA ascii, binary and
// binary_compressed), because PCL's PCDReader crashes on untrusted input (an empty file, random
// bytes, a zero compressed size, flipped header fields). The header is checked field by field
// (FIELDS, SIZE, TYPE, COUNT agree; WIDTH x HEIGHT = POINTS; a DATA line), and the body's length
// against what the header declares before anything is allocated. Agreement with PCL's reader
// on the files PCL writes is a test.
#pragma once
#include <string>
#include <string_view>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

// `bytes` is the whole file; messages name it `name`.
Result<Cloud> ParsePcd(const std::string& name, std::string_view bytes);

// LZF decompression (the compression of DATA binary_compressed): true only when `in` decodes to
// exactly out_size bytes without reading or writing out of bounds.
bool LzfDecompress(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size);

}  // namespace phenorig::traits
