// Where LAS keeps things (ASPRS LAS 1.4 R15, with 1.0-1.3 as its prefixes): header offsets,
// record sizes, the GeoTIFF keys and field names the reader and writer share. LAS is
// little-endian, as this host is.
#pragma once
#include <cstdint>
#include <cstring>

namespace phenorig::traits::las {

template <class T>
T Get(const char* base, uint64_t offset) {
  T v;
  std::memcpy(&v, base + offset, sizeof v);
  return v;
}

template <class T>
void Put(char* base, uint64_t offset, T v) {
  std::memcpy(base + offset, &v, sizeof v);
}

// Public header block.
inline constexpr uint64_t kGlobalEncoding = 6, kVersionMajor = 24, kVersionMinor = 25, kSystemId = 26, kSoftware = 58,
                          kCreationDay = 90, kCreationYear = 92, kHeaderSize = 94, kPointDataOffset = 96, kVlrCount = 100,
                          kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107, kLegacyByReturn = 111,
                          kScale = 131, kOffset = 155, kMaxX = 179, kWaveformStart = 227, kEvlrStart = 235,
                          kEvlrCount = 243, kCount64 = 247;
inline constexpr uint64_t kHeader12 = 227, kHeader13 = 235, kHeader14 = 375;
inline constexpr uint64_t kVlrHeader = 54, kEvlrHeader = 60;

// The shortest record of each point format 0-10.
inline constexpr uint16_t kMinRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

// Formats 6-10 store the scan angle in steps of 0.006 degrees.
inline constexpr double kExtendedAngleDeg = 0.006;

// LASF_Projection records, and the GeoTIFF keys read from the key directory.
inline constexpr uint16_t kWktRecord = 2112, kGeoKeysRecord = 34735;
inline constexpr uint16_t kModelTypeKey = 1024, kGeographicKey = 2048, kProjectedCsKey = 3072;

// Cloud scalar names of the LAS point fields.
inline constexpr const char* kIntensity = "intensity";
inline constexpr const char* kClassification = "classification";
inline constexpr const char* kReturnNumber = "return_number";
inline constexpr const char* kNumberOfReturns = "number_of_returns";
inline constexpr const char* kScanAngle = "scan_angle";
inline constexpr const char* kUserData = "user_data";
inline constexpr const char* kPointSourceId = "point_source_id";
inline constexpr const char* kNir = "nir";

}  // namespace phenorig::traits::las
