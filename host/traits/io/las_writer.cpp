#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <vector>

#include "las.hpp"
#include "las_layout.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::traits {

namespace {

using namespace las;

// One VLR: its 54-byte header and body.
std::string Vlr(const char* user, uint16_t id, const std::string& body, const char* description) {
  std::string out(kVlrHeader, '\0');
  std::strncpy(out.data() + 2, user, 16);
  Put<uint16_t>(out.data(), 18, id);
  Put<uint16_t>(out.data(), 20, static_cast<uint16_t>(body.size()));
  std::strncpy(out.data() + 22, description, 32);
  return out + body;
}

// The CRS as LAS records: OGC WKT as it is, "EPSG:n" as a GeoTIFF key directory.
Result<std::string> CrsVlrs(const std::string& path, const std::string& crs) {
  if (crs.empty()) return std::string();
  if (crs.rfind("EPSG:", 0) == 0) {
    char* end = nullptr;
    const long code = std::strtol(crs.c_str() + 5, &end, 10);
    if (end == crs.c_str() + 5 || *end != '\0' || code <= 0 || code > 65535)
      return Fail(ErrorCode::kInvalidArgument, path + ": cannot write CRS '" + crs + "' (EPSG codes are 1 to 65535)");
    // EPSG's geographic 2D systems are numbered 4000-4999; the others here are projected.
    const bool geographic = code >= 4000 && code < 5000;
    const uint16_t keys[] = {1, 1, 0, 2,  // directory version 1.1.0, two keys
                             kModelTypeKey, 0, 1, static_cast<uint16_t>(geographic ? 2 : 1),
                             geographic ? kGeographicKey : kProjectedCsKey, 0, 1, static_cast<uint16_t>(code)};
    std::string body(sizeof keys, '\0');
    std::memcpy(body.data(), keys, sizeof keys);
    return Vlr("LASF_Projection", kGeoKeysRecord, body, "GeoTIFF GeoKeyDirectoryTag");
  }
  if (crs.size() > 65534) return Fail(ErrorCode::kInvalidArgument, path + ": the CRS's WKT is longer than a LAS record holds");
  return Vlr("LASF_Projection", kWktRecord, crs + '\0', "OGC coordinate system WKT");
}

const std::vector<float>* Scalar(const Cloud& c, const char* name) {
  auto it = c.scalars.find(name);
  return it == c.scalars.end() ? nullptr : &it->second;
}

template <class T>
T Clamped(const std::vector<float>* values, size_t i, double lo, double hi) {
  if (values == nullptr) return T{};
  const double v = (*values)[i];
  return static_cast<T>(std::isfinite(v) ? std::clamp(std::round(v), lo, hi) : 0);
}

}  // namespace

Result<void> WriteLas(const std::string& path, const Cloud& cloud, const LasWriteOptions& o) {
  if (!(o.scale > 0) || !std::isfinite(o.scale)) return Fail(ErrorCode::kInvalidArgument, path + ": the LAS scale must be positive");
  if (cloud.size() > std::numeric_limits<uint32_t>::max())
    return Fail(ErrorCode::kInvalidArgument, path + ": LAS 1.2 holds at most 4294967295 points; split the cloud");
  auto vlrs = CrsVlrs(path, cloud.crs);
  if (!vlrs) return tl::unexpected(vlrs.error());
  const int format = cloud.has_rgb() ? 2 : 0;
  const uint16_t record = kMinRecord[format];
  // The offset: the origin on the scale's grid, so every point's integer is small and exact.
  const Eigen::Vector3d offset = (cloud.origin / o.scale).array().round() * o.scale;
  std::vector<Eigen::Matrix<int32_t, 3, 1>> q(cloud.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d steps = ((cloud.World(i) - offset) / o.scale).array().round();
    if (!steps.allFinite() || steps.cwiseAbs().maxCoeff() > std::numeric_limits<int32_t>::max())
      return Fail(ErrorCode::kInvalidArgument, path + ": point " + std::to_string(i) + " lies too far from the others for a LAS scale of " +
                                                   std::to_string(o.scale) + " m");
    q[i] = steps.cast<int32_t>();
    const Eigen::Vector3d p = steps * o.scale + offset;
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (cloud.empty()) lo = hi = offset;

  std::string header(kHeader12, '\0');
  char* h = header.data();
  std::memcpy(h, "LASF", 4);
  Put<uint8_t>(h, kVersionMajor, 1), Put<uint8_t>(h, kVersionMinor, 2);
  std::strncpy(h + kSystemId, "OTHER", 32);
  std::strncpy(h + kSoftware, "phenorig", 32);
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  Put<uint16_t>(h, kCreationDay, static_cast<uint16_t>(tm.tm_yday + 1));
  Put<uint16_t>(h, kCreationYear, static_cast<uint16_t>(tm.tm_year + 1900));
  Put<uint16_t>(h, kHeaderSize, kHeader12);
  Put<uint32_t>(h, kPointDataOffset, static_cast<uint32_t>(kHeader12 + vlrs->size()));
  Put<uint32_t>(h, kVlrCount, vlrs->empty() ? 0u : 1u);
  Put<uint8_t>(h, kPointFormat, static_cast<uint8_t>(format));
  Put<uint16_t>(h, kRecordLength, record);
  Put<uint32_t>(h, kLegacyCount, static_cast<uint32_t>(cloud.size()));
  for (int a = 0; a < 3; ++a) {
    Put<double>(h, kScale + 8 * a, o.scale);
    Put<double>(h, kOffset + 8 * a, offset[a]);
    Put<double>(h, kMaxX + 16 * a, hi[a]);
    Put<double>(h, kMaxX + 16 * a + 8, lo[a]);
  }

  const auto* intensity = Scalar(cloud, kIntensity);
  const auto* classification = Scalar(cloud, kClassification);
  const auto* return_number = Scalar(cloud, kReturnNumber);
  const auto* returns = Scalar(cloud, kNumberOfReturns);
  const auto* angle = Scalar(cloud, kScanAngle);
  const auto* user = Scalar(cloud, kUserData);
  const auto* source = Scalar(cloud, kPointSourceId);
  uint32_t by_return[5] = {0, 0, 0, 0, 0};
  const size_t points_at = header.size() + vlrs->size();
  std::string file = header + *vlrs;
  file.resize(points_at + cloud.size() * record, '\0');
  for (size_t i = 0; i < cloud.size(); ++i) {
    char* p = file.data() + points_at + i * record;
    for (int a = 0; a < 3; ++a) Put<int32_t>(p, 4 * a, q[i][a]);
    Put<uint16_t>(p, 12, Clamped<uint16_t>(intensity, i, 0, 65535));
    // A point of a single-return sensor (no return fields) is its pulse's first and only return.
    const uint8_t r = return_number ? Clamped<uint8_t>(return_number, i, 0, 7) : 1;
    const uint8_t nr = returns ? Clamped<uint8_t>(returns, i, 0, 7) : 1;
    Put<uint8_t>(p, 14, static_cast<uint8_t>(r | (nr << 3)));
    if (r >= 1 && r <= 5) ++by_return[r - 1];
    Put<uint8_t>(p, 15, Clamped<uint8_t>(classification, i, 0, 31));
    Put<int8_t>(p, 16, Clamped<int8_t>(angle, i, -90, 90));
    Put<uint8_t>(p, 17, Clamped<uint8_t>(user, i, 0, 255));
    Put<uint16_t>(p, 18, Clamped<uint16_t>(source, i, 0, 65535));
    if (format == 2)
      for (int c = 0; c < 3; ++c) Put<uint16_t>(p, 20 + 2 * c, static_cast<uint16_t>(cloud.rgb[i][c] * 257));
  }
  for (int k = 0; k < 5; ++k) Put<uint32_t>(file.data(), kLegacyByReturn + 4 * k, by_return[k]);
  return WriteFileAtomically(path, file);
}

}  // namespace phenorig::traits
