// A frame as PNG bytes: the scan folder's format, and what `camera grab` writes. Compression
// level 1: a 1280x1024 frame in about 30 ms on one core, within 10 % of the default level's size
// for camera images (sensor noise does not compress).
#pragma once
#include <cstdint>
#include <vector>

#include "camera/camera.hpp"
#include "util/result.hpp"

namespace phenorig::acquire {

Result<std::vector<uint8_t>> EncodePng(const camera::Frame& frame);

}  // namespace phenorig::acquire
