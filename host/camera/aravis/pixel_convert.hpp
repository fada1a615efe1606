// Aravis pixel formats to 8-bit RGB: Mono8 and RGB8 directly, Bayer by bilinear demosaicing
// (our own, a few lines, so the rig needs no OpenCV for it).
#pragma once
#include <arv.h>

#include <cstdint>
#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::camera {

std::string PixelFormatName(ArvPixelFormat format);
Result<std::vector<uint8_t>> ToRgb8(ArvPixelFormat format, const uint8_t* data, size_t size, int width, int height);

}  // namespace phenorig::camera
