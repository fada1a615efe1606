// What a PLY vertex element and a PCD file have in common: a list of named, typed fields per
// point. One decoder for a field's bytes and one assembly of Cloud from the fields, so the PLY
// and PCD readers cannot disagree about what a file means (which names are positions, colours
// or normals is field_names.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "field_names.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct PointField {
  std::string name;
  char kind = 'f';  // 'i' signed integer, 'u' unsigned integer, 'f' floating point
  int bytes = 4;    // 1, 2, 4 or 8 (floating point: 4 or 8)
  int count = 1;    // values per point; fields of more than one value are not read into Cloud
};

// One value of `kind` and `bytes` at p, in the file's byte order (swap: big-endian file).
inline double DecodeValue(const uint8_t* p, char kind, int bytes, bool swap) {
  uint8_t raw[8];
  std::memcpy(raw, p, static_cast<size_t>(bytes));
  if (swap) std::reverse(raw, raw + bytes);
  auto as = [&](auto v) {
    std::memcpy(&v, raw, sizeof v);
    return static_cast<double>(v);
  };
  if (kind == 'f') return bytes == 4 ? as(float{}) : as(double{});
  if (kind == 'u') {
    switch (bytes) {
      case 1: return as(uint8_t{});
      case 2: return as(uint16_t{});
      case 4: return as(uint32_t{});
      default: return as(uint64_t{});
    }
  }
  switch (bytes) {
    case 1: return as(int8_t{});
    case 2: return as(int16_t{});
    case 4: return as(int32_t{});
    default: return as(int64_t{});
  }
}

// The 4 bytes at p as an integer, whatever the field's type: PCL's packed colour 0x00RRGGBB lives
// in a float field, and a float round trip would not keep a NaN-patterned 0xFFRRGGBB.
inline uint32_t DecodeBits32(const uint8_t* p, bool swap) {
  uint8_t raw[4];
  std::memcpy(raw, p, 4);
  if (swap) std::reverse(raw, raw + 4);
  uint32_t v;
  std::memcpy(&v, raw, 4);
  return v;
}

// Builds a Cloud of n points from `fields`. Source gives field f of point i:
//   double Value(size_t i, size_t f) const;  uint32_t Bits32(size_t i, size_t f) const;
// (Bits32 is asked only of 4-byte fields). Fails when x, y or z is missing.
template <class Source>
Result<Cloud> AssembleCloud(const std::string& path, const std::vector<PointField>& fields, size_t n, const Source& src) {
  auto find = [&](const auto& alternatives) -> int {
    for (const char* name : alternatives)
      for (size_t f = 0; f < fields.size(); ++f)
        if (fields[f].name == name && fields[f].count == 1) return static_cast<int>(f);
    return -1;
  };
  const int x = find(names::kX), y = find(names::kY), z = find(names::kZ);
  if (x < 0 || y < 0 || z < 0) return Fail(ErrorCode::kInvalidArgument, path + ": the points have no x, y and z properties");
  Cloud c;
  c.xyz.resize(n);
  auto at = [&](size_t i) { return Eigen::Vector3d(src.Value(i, x), src.Value(i, y), src.Value(i, z)); };
  // Double coordinates far from zero (a field's UTM) keep their precision through an origin.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  // (Float coordinates have already lost what an origin would keep: they skip this pass.)
  auto exact = [&](int f) { return fields[f].bytes == 8 || fields[f].kind != 'f'; };
  if (exact(x) || exact(y) || exact(z))
    for (size_t i = 0; i < n; ++i)
      if (const Eigen::Vector3d p = at(i); p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  c.origin = n > 0 && lo.allFinite() ? OriginFor(lo, hi) : Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) c.xyz[i] = Eigen::Vector3d(at(i) - c.origin).cast<float>();
  auto channel = [](double v) { return static_cast<uint8_t>(std::clamp(v, 0.0, 255.0)); };
  const int r = find(names::kRed), g = find(names::kGreen), b = find(names::kBlue);
  const int packed = find(names::kPackedColour);
  if (r >= 0 && g >= 0 && b >= 0) {
    c.rgb.resize(n);
    for (size_t i = 0; i < n; ++i) c.rgb[i] = {channel(src.Value(i, r)), channel(src.Value(i, g)), channel(src.Value(i, b))};
  } else if (packed >= 0 && fields[packed].bytes == 4) {
    c.rgb.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t v = src.Bits32(i, packed);
      c.rgb[i] = {static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
    }
  }
  const int nx = find(names::kNormalX), ny = find(names::kNormalY), nz = find(names::kNormalZ);
  if (nx >= 0 && ny >= 0 && nz >= 0) {
    c.normals.resize(n);
    for (size_t i = 0; i < n; ++i)
      c.normals[i] = Eigen::Vector3d(src.Value(i, nx), src.Value(i, ny), src.Value(i, nz)).cast<float>();
  }
  for (size_t f = 0; f < fields.size(); ++f) {
    if (names::IsMapped(fields[f].name) || fields[f].count != 1) continue;
    std::vector<float>& v = c.scalars[fields[f].name];
    v.resize(n);
    for (size_t i = 0; i < n; ++i) v[i] = static_cast<float>(src.Value(i, f));
  }
  return c;
}

}  // namespace phenorig::traits
