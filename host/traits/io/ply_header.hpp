// Just enough of a PLY header to check a file before PCL reads it: the format, the elements
// with their counts and properties, and where the data starts.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "util/result.hpp"

namespace phenorig::traits {

struct PlyProperty {
  std::string name;
  std::string type;     // char, uchar, short, ushort, int, uint, float, double (or the intN names)
  int bytes = 0;        // size of a scalar property, or of a list's items
  bool list = false;
  int count_bytes = 0;  // size of a list's count
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool FixedSize() const;
  uint64_t RowBytes() const;  // for fixed-size elements
};

struct PlyHeader {
  enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
  Format format = Format::kAscii;
  std::vector<PlyElement> elements;
  uint64_t data_offset = 0;  // bytes before the first data byte
};

// Parses the header of `path`; errors name the file and the header line.
Result<PlyHeader> ReadPlyHeader(const std::string& path);
// Checks the data against the header's counts: a truncated file, or an ASCII body with fewer
// lines than declared, is an error naming the element and how far the data goes.
Result<void> CheckPlyBody(const std::string& path, const PlyHeader& header);

}  // namespace phenorig::traits
