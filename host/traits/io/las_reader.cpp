#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "las.hpp"
#include "las_layout.hpp"
#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

using namespace las;

// Where the records of one point format keep their fields (offsets in bytes; -1: absent).
struct Layout {
  bool extended = false;  // formats 6-10: 4-bit return numbers, full-byte classification, 16-bit angle
  int rgb = -1, nir = -1;
};

Layout LayoutOf(int format) {
  Layout l;
  l.extended = format >= 6;
  switch (format) {
    case 2: l.rgb = 20; break;
    case 3: case 5: l.rgb = 28; break;
    case 7: l.rgb = 30; break;
    case 8: case 10: l.rgb = 30, l.nir = 36; break;
    default: break;
  }
  return l;
}

// The CRS from the (E)VLRs: OGC WKT wins over the GeoTIFF keys, as LAS 1.4 says.
struct CrsFound {
  std::string wkt;
  int epsg = 0;
};

// GeoKeyDirectoryTag: a header of 4 shorts, then entries of 4 (key, location, count, value).
int EpsgOfGeoKeys(std::string_view record) {
  const size_t shorts = record.size() / 2;
  if (shorts < 4) return 0;
  const auto at = [&](size_t k) { return Get<uint16_t>(record.data(), 2 * k); };
  const size_t keys = std::min<size_t>(at(3), (shorts - 4) / 4);
  int projected = 0, geographic = 0;
  for (size_t k = 0; k < keys; ++k) {
    const uint16_t id = at(4 + 4 * k), location = at(5 + 4 * k), value = at(7 + 4 * k);
    if (location != 0 || value == 0 || value == 32767) continue;  // elsewhere, or user-defined
    if (id == kProjectedCsKey) projected = value;
    if (id == kGeographicKey) geographic = value;
  }
  return projected != 0 ? projected : geographic;
}

void ReadCrsRecord(std::string_view user, uint16_t id, std::string_view body, CrsFound& crs) {
  if (user != "LASF_Projection") return;
  if (id == kWktRecord) crs.wkt = std::string(body.substr(0, body.find('\0')));
  if (id == kGeoKeysRecord) crs.epsg = EpsgOfGeoKeys(body);
}

std::string UserId(const char* p) {
  std::string s(p, 16);
  return s.substr(0, s.find('\0'));
}

std::string LazLine(const std::string& name) {
  return name + ": LAZ (compressed LAS) is not read here: decompress it to LAS first (laszip -i " + name +
         " -o plot.las, or pdal translate " + name + " plot.las) and read that";
}

}  // namespace

Result<LasPoints> OpenLas(const std::string& name, std::string_view bytes) {
  auto bad = [&](const std::string& what) { return Fail(ErrorCode::kInvalidArgument, name + ": " + what); };
  const char* d = bytes.data();
  const uint64_t size = bytes.size();
  if (size < 4 || std::memcmp(d, "LASF", 4) != 0) return bad("not a LAS file (it does not start with LASF)");
  if (size < kHeader12) return bad("truncated LAS header (" + std::to_string(size) + " bytes; LAS needs at least 227)");
  const int major = Get<uint8_t>(d, kVersionMajor), minor = Get<uint8_t>(d, kVersionMinor);
  if (major != 1 || minor > 4)
    return bad("LAS version " + std::to_string(major) + "." + std::to_string(minor) + " is not supported (1.0 to 1.4)");
  const uint16_t header_size = Get<uint16_t>(d, kHeaderSize);
  const uint64_t needed = minor >= 4 ? kHeader14 : minor == 3 ? kHeader13 : kHeader12;
  if (header_size < needed)
    return bad("the header says it has " + std::to_string(header_size) + " bytes, less than LAS 1." + std::to_string(minor) +
               "'s " + std::to_string(needed));
  if (size < header_size) return bad("truncated LAS header (" + std::to_string(size) + " of " + std::to_string(header_size) + " bytes)");
  const uint32_t data_offset = Get<uint32_t>(d, kPointDataOffset);
  const uint32_t vlr_count = Get<uint32_t>(d, kVlrCount);
  const uint8_t format_byte = Get<uint8_t>(d, kPointFormat);
  const uint16_t record = Get<uint16_t>(d, kRecordLength);
  // LASzip marks compressed points by the format's two high bits (and a VLR of its own).
  if (format_byte & 0xC0) return Fail(ErrorCode::kInvalidArgument, LazLine(name));
  const int format = format_byte;
  if (format > 10) return bad("point format " + std::to_string(format) + " is not defined (LAS has 0 to 10)");
  if (record < kMinRecord[format])
    return bad("the point record length " + std::to_string(record) + " is shorter than format " + std::to_string(format) +
               "'s " + std::to_string(kMinRecord[format]) + " bytes");
  if (data_offset < header_size || data_offset > size)
    return bad("the point data offset " + std::to_string(data_offset) + " lies " +
               (data_offset < header_size ? "inside the header" : "beyond the file's " + std::to_string(size) + " bytes"));

  CrsFound crs;
  uint64_t at = header_size;
  for (uint32_t v = 0; v < vlr_count; ++v) {
    if (at + kVlrHeader > data_offset)
      return bad("variable-length record " + std::to_string(v + 1) + " of " + std::to_string(vlr_count) +
                 " runs past the point data offset " + std::to_string(data_offset));
    const std::string user = UserId(d + at + 2);
    const uint16_t id = Get<uint16_t>(d, at + 18), length = Get<uint16_t>(d, at + 20);
    if (at + kVlrHeader + length > data_offset)
      return bad("variable-length record " + std::to_string(v + 1) + " (" + Printable(user) + " " + std::to_string(id) + ", " +
                 std::to_string(length) + " bytes) runs past the point data offset " + std::to_string(data_offset));
    if (user == "laszip encoded") return Fail(ErrorCode::kInvalidArgument, LazLine(name));
    ReadCrsRecord(user, id, bytes.substr(at + kVlrHeader, length), crs);
    at += kVlrHeader + length;
  }

  uint64_t count = Get<uint32_t>(d, kLegacyCount);
  uint64_t points_end = size;  // where the points must end: the file's end, or the first EVLR
  if (minor >= 4) {
    const uint64_t count64 = Get<uint64_t>(d, kCount64);
    if (count != 0 && count64 != 0 && count != count64)
      return bad("the header's two point counts disagree (" + std::to_string(count) + " and " + std::to_string(count64) + ")");
    if (count64 != 0) count = count64;
    const uint64_t evlr_start = Get<uint64_t>(d, kEvlrStart);
    const uint32_t evlrs = Get<uint32_t>(d, kEvlrCount);
    if (evlrs > 0) {
      if (evlr_start < data_offset || evlr_start > size)
        return bad("the first extended VLR's offset " + std::to_string(evlr_start) + " lies outside the file's points and end");
      points_end = evlr_start;
      uint64_t e = evlr_start;
      for (uint32_t v = 0; v < evlrs; ++v) {
        if (e + kEvlrHeader > size)
          return bad("extended VLR " + std::to_string(v + 1) + " of " + std::to_string(evlrs) + " runs past the end of the file");
        const uint64_t length = Get<uint64_t>(d, e + 20);
        if (length > size - e - kEvlrHeader)
          return bad("extended VLR " + std::to_string(v + 1) + " of " + std::to_string(evlrs) + " says it has " +
                     std::to_string(length) + " bytes, past the end of the file");
        ReadCrsRecord(UserId(d + e + 2), Get<uint16_t>(d, e + 18), bytes.substr(e + kEvlrHeader, length), crs);
        e += kEvlrHeader + length;
      }
    }
  }
  if (minor == 3 || minor == 4) {
    // LAS 1.3's waveform packets may follow the points inside the file.
    const uint64_t waveform = Get<uint64_t>(d, kWaveformStart);
    if (waveform > data_offset && waveform < points_end) points_end = waveform;
  }
  const uint64_t room = points_end - data_offset;
  if (count > room / record) {
    const uint64_t whole = room / record;
    return bad("the header promises " + std::to_string(count) + " points of " + std::to_string(record) +
               " bytes, but only " + std::to_string(whole) + " whole records follow offset " + std::to_string(data_offset) +
               (whole < count ? " (point " + std::to_string(whole + 1) + " is the first missing): truncated, or the count lies" : ""));
  }
  if (room - count * record >= record && points_end == size)
    return bad("the file holds " + std::to_string((room - count * record) / record) + " more point records than the header's " +
               std::to_string(count) + ": the point count lies");

  const Eigen::Vector3d scale(Get<double>(d, kScale), Get<double>(d, kScale + 8), Get<double>(d, kScale + 16));
  const Eigen::Vector3d offset(Get<double>(d, kOffset), Get<double>(d, kOffset + 8), Get<double>(d, kOffset + 16));
  if (!scale.allFinite() || (scale.array() == 0).any() || !offset.allFinite() || offset.cwiseAbs().maxCoeff() > 1e9)
    return bad("the header's scale factors or offsets are not usable (scale " + std::to_string(scale.x()) + ", " +
               std::to_string(scale.y()) + ", " + std::to_string(scale.z()) + ")");

  LasPoints view;
  view.records_ = d + data_offset;
  view.record_ = record;
  view.scale_ = scale, view.offset_ = offset;
  const Layout layout = LayoutOf(format);
  view.extended_ = layout.extended, view.rgb_ = layout.rgb, view.nir_ = layout.nir;
  view.crs = !crs.wkt.empty() ? crs.wkt : crs.epsg != 0 ? "EPSG:" + std::to_string(crs.epsg) : "";
  view.info.version_major = major, view.info.version_minor = minor;
  view.info.point_format = format;
  view.info.points = count;
  view.info.scale = scale, view.info.offset = offset;
  std::string software(d + kSoftware, 32);
  view.info.software = software.substr(0, software.find('\0'));
  // One pass over every record: the points' box (the origin every part read shares) and whether
  // the colours are 16-bit (LAS says so; many writers store 8-bit values there: values above 255
  // anywhere mean the file is 16-bit).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  uint16_t top = 0;
  for (uint64_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p = view.World(i);
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    if (layout.rgb >= 0)
      for (int c = 0; c < 3; ++c) top = std::max(top, Get<uint16_t>(view.records_ + i * record, layout.rgb + 2 * c));
  }
  if (count > 0) view.origin = OriginFor(lo, hi), view.low = lo, view.high = hi;
  view.rgb_shift_ = top > 255 ? 8 : 0;
  return view;
}

Eigen::Vector3d LasPoints::World(uint64_t i) const {
  const char* p = records_ + i * record_;
  return Eigen::Vector3d(Get<int32_t>(p, 0), Get<int32_t>(p, 4), Get<int32_t>(p, 8)).cwiseProduct(scale_) + offset_;
}

template <class Index>
Cloud LasPoints::Decode(size_t n, Index index) const {
  Cloud cloud;
  cloud.crs = crs;
  cloud.origin = origin;
  cloud.xyz.resize(n);
  for (size_t k = 0; k < n; ++k) cloud.xyz[k] = (World(index(k)) - origin).template cast<float>();
  std::vector<float> intensity(n), classification(n), return_number(n), returns(n), angle(n), user(n), source(n), nir;
  for (size_t k = 0; k < n; ++k) {
    const char* p = records_ + index(k) * record_;
    intensity[k] = Get<uint16_t>(p, 12);
    const uint8_t r = Get<uint8_t>(p, 14);
    if (extended_) {
      return_number[k] = r & 0x0F, returns[k] = r >> 4;
      classification[k] = Get<uint8_t>(p, 16);
      user[k] = Get<uint8_t>(p, 17);
      angle[k] = static_cast<float>(Get<int16_t>(p, 18) * kExtendedAngleDeg);
      source[k] = Get<uint16_t>(p, 20);
    } else {
      return_number[k] = r & 0x07, returns[k] = (r >> 3) & 0x07;
      classification[k] = Get<uint8_t>(p, 15) & 0x1F;
      angle[k] = Get<int8_t>(p, 16);
      user[k] = Get<uint8_t>(p, 17);
      source[k] = Get<uint16_t>(p, 18);
    }
  }
  if (rgb_ >= 0) {
    cloud.rgb.resize(n);
    for (size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c)
        cloud.rgb[k][c] = static_cast<uint8_t>(Get<uint16_t>(records_ + index(k) * record_, rgb_ + 2 * c) >> rgb_shift_);
  }
  if (nir_ >= 0) {
    nir.resize(n);
    for (size_t k = 0; k < n; ++k) nir[k] = Get<uint16_t>(records_ + index(k) * record_, nir_);
  }
  auto keep = [&](const char* field, std::vector<float>& values) {
    if (std::any_of(values.begin(), values.end(), [](float v) { return v != 0; })) cloud.scalars[field] = std::move(values);
  };
  keep(kIntensity, intensity);
  keep(kClassification, classification);
  keep(kReturnNumber, return_number);
  keep(kNumberOfReturns, returns);
  keep(kScanAngle, angle);
  keep(kUserData, user);
  keep(kPointSourceId, source);
  keep(kNir, nir);
  return cloud;
}

Cloud LasPoints::ReadAll() const {
  return Decode(static_cast<size_t>(info.points), [](size_t k) { return static_cast<uint64_t>(k); });
}

Cloud LasPoints::Read(const std::vector<uint64_t>& which) const {
  return Decode(which.size(), [&](size_t k) { return which[k]; });
}

Result<Cloud> ParseLas(const std::string& name, std::string_view bytes, LasInfo* info) {
  auto view = OpenLas(name, bytes);
  if (!view) return tl::unexpected(view.error());
  if (info != nullptr) *info = view->info;
  return view->ReadAll();
}

}  // namespace phenorig::traits
