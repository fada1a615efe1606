// Reading and writing point clouds.
//
// PLY (ASCII, binary little and big endian, float or double, any extra properties, PlantEye's
// x y z intensity xpos profile) and PCD (ascii, binary, binary_compressed) are read with PCL's
// readers, which handle arbitrary fields. A PLY header is checked against the file first, so a
// truncated file or a header that lies about its count gets a message that says so instead of
// PCL's generic failure. Writing is our own binary little-endian PLY with standard property
// names (CloudCompare and Open3D open it), written atomically. Text clouds (.xyz, .csv, .txt)
// are read by text_cloud.hpp.
#pragma once
#include <string>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct ReadOptions {
  bool drop_non_finite = true;  // NaN or infinite coordinates: drop and count (else refuse)
  std::string columns;          // XYZ/CSV text: column spec, e.g. "x,y,z,r,g,b" (see text_cloud.hpp)
};

struct ReadReport {
  size_t points_read = 0;
  size_t non_finite_dropped = 0;
};

Result<Cloud> ReadCloud(const std::string& path, const ReadOptions& options = {}, ReadReport* report = nullptr);
// Binary little-endian PLY: x y z (float), nx ny nz, red green blue, then each scalar as float.
Result<void> WritePly(const std::string& path, const Cloud& cloud);
// CSV with a header line: x,y,z[,nx,ny,nz][,r,g,b][,scalar...]; readable back by ReadCloud.
Result<void> WriteCsv(const std::string& path, const Cloud& cloud);
// By extension: .csv, .xyz or .txt as CSV, anything else as binary PLY.
Result<void> WriteCloud(const std::string& path, const Cloud& cloud);

}  // namespace phenorig::traits
