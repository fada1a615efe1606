// LAS (ASPRS LAS 1.0 to 1.4, point formats 0 to 10): our own reader and writer; no Debian
// package reads LAS. The reader checks the header against the file before it allocates (header
// and record sizes, the point count against the bytes there, every VLR and EVLR inside the
// file) and names what lies; LAZ (compressed LAS) is refused with how to decompress it.
//
// Into Cloud: positions scaled and offset by the header, in double, about an origin near the
// points (Cloud::origin); the CRS from the OGC WKT record, else the GeoTIFF key directory's EPSG
// code; colour (16-bit channels to 8, or 8-bit values as they are, which many writers store);
// scalars intensity, classification, return_number, number_of_returns, scan_angle (degrees),
// user_data, point_source_id and nir, each left out when every point has 0 there. GPS time and
// waveform packets are not kept.
#pragma once
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct LasInfo {
  int version_major = 1, version_minor = 2;
  int point_format = 0;
  uint64_t points = 0;
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001), offset = Eigen::Vector3d::Zero();
  std::string software;  // the header's generating software
};

// `bytes` is the whole file; messages name it `name`.
Result<Cloud> ParseLas(const std::string& name, std::string_view bytes, LasInfo* info = nullptr);

// A LAS file's points checked against the file but not decoded: the records stay in the bytes
// (a mapped file, which must outlive this), so a field larger than memory is read a part at a
// time. Every part shares one origin near the points, so parts line up in world coordinates.
class LasPoints {
 public:
  LasInfo info;
  std::string crs;  // as Cloud::crs
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero();  // the points' box, world coordinates

  Eigen::Vector3d World(uint64_t i) const;  // point i's position, i < info.points
  bool has_rgb() const { return rgb_ >= 0; }
  Cloud ReadAll() const;
  Cloud Read(const std::vector<uint64_t>& which) const;  // those points, in that order

 private:
  friend Result<LasPoints> OpenLas(const std::string& name, std::string_view bytes);
  template <class Index>
  Cloud Decode(size_t n, Index index) const;
  const char* records_ = nullptr;
  uint16_t record_ = 0;
  Eigen::Vector3d scale_ = Eigen::Vector3d::Ones(), offset_ = Eigen::Vector3d::Zero();
  bool extended_ = false;
  int rgb_ = -1, nir_ = -1, rgb_shift_ = 0;
};
Result<LasPoints> OpenLas(const std::string& name, std::string_view bytes);

struct LasWriteOptions {
  double scale = 0.001;  // coordinates are whole multiples of this (metres): 1 mm
};

// LAS 1.2, point format 2 with colour or 0 without, written atomically. Positions in world
// coordinates (origin + xyz), offset by the origin; the CRS as an OGC WKT record, or a GeoTIFF
// key directory for "EPSG:n" (EPSG 4000-4999 as geographic, others as projected). The scalars
// named as the reader names them fill their fields (clamped to the field's range).
Result<void> WriteLas(const std::string& path, const Cloud& cloud, const LasWriteOptions& options = {});

}  // namespace phenorig::traits
