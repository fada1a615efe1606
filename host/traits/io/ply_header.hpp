// A PLY header, checked strictly: the format, each element with its count and properties, and
// where the data starts. Counts are digits only (no sign), types are the eight of the PLY
// specification (and their intN / floatN spellings), names are unique within an element.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "util/result.hpp"

namespace phenorig::traits {

struct PlyProperty {
  std::string name;
  char kind = 'f';      // 'i', 'u' or 'f' of the value (a list's items)
  int bytes = 0;        // size of the value (a list's items)
  bool list = false;
  char count_kind = 'u';
  int count_bytes = 0;  // size of a list's count
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  int header_line = 0;  // where the element is declared, for messages
  bool FixedSize() const;
  uint64_t RowBytes() const;  // binary size of a row of a fixed-size element
};

struct PlyHeader {
  enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
  Format format = Format::kAscii;
  std::vector<PlyElement> elements;
  uint64_t data_offset = 0;  // bytes before the first data byte
  std::string crs;           // from a "comment crs ..." line (as WritePly writes it), or empty
};

// Parses the header at the start of `file` (the whole file's bytes); errors name `path` and
// the header line, and quote the file's text printably.
Result<PlyHeader> ParsePlyHeader(const std::string& path, std::string_view file);

}  // namespace phenorig::traits
