#include "ply_header.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace phenorig::traits {

namespace {

int TypeBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

}  // namespace

bool PlyElement::FixedSize() const {
  for (const PlyProperty& p : properties)
    if (p.list) return false;
  return true;
}

uint64_t PlyElement::RowBytes() const {
  uint64_t n = 0;
  for (const PlyProperty& p : properties) n += static_cast<uint64_t>(p.bytes);
  return n;
}

Result<PlyHeader> ReadPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot open for reading");
  PlyHeader h;
  std::string line;
  int line_no = 0;
  auto bad = [&](const std::string& what) {
    return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " + what);
  };
  bool format_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (line_no == 1) {
      if (word != "ply") return bad("not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (word == "format") {
      std::string f;
      words >> f;
      if (f == "ascii") h.format = PlyHeader::Format::kAscii;
      else if (f == "binary_little_endian") h.format = PlyHeader::Format::kBinaryLittleEndian;
      else if (f == "binary_big_endian") h.format = PlyHeader::Format::kBinaryBigEndian;
      else return bad("unknown PLY format '" + f + "'");
      format_seen = true;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      try {
        size_t used = 0;
        e.count = std::stoull(count, &used);
        if (used != count.size()) throw std::invalid_argument(count);
      } catch (const std::exception&) {
        return bad("element '" + e.name + "' has no valid count ('" + count + "')");
      }
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) return bad("a property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.list = true;
        p.count_bytes = TypeBytes(count_type);
        p.bytes = TypeBytes(item_type);
        if (p.count_bytes == 0 || p.bytes == 0) return bad("unknown list types '" + count_type + " " + item_type + "'");
      } else {
        words >> p.name;
        p.type = type;
        p.bytes = TypeBytes(type);
        if (p.bytes == 0) return bad("unknown property type '" + type + "' for '" + p.name + "'");
      }
      h.elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      if (!format_seen) return bad("no 'format' line in the header");
      h.data_offset = static_cast<uint64_t>(in.tellg());
      return h;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      return bad("unexpected header line '" + line + "'");
    }
  }
  return Fail(ErrorCode::kInvalidArgument, path + ": the PLY header has no end_header line");
}

Result<void> CheckPlyBody(const std::string& path, const PlyHeader& h) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return Fail(ErrorCode::kIo, path + ": " + ec.message());
  if (h.format != PlyHeader::Format::kAscii) {
    // Fixed-size elements up to the first list can be checked exactly from the file size.
    uint64_t offset = h.data_offset;
    for (const PlyElement& e : h.elements) {
      if (!e.FixedSize()) return {};
      const uint64_t need = e.count * e.RowBytes();
      if (offset + need > size) {
        const uint64_t whole = e.RowBytes() > 0 && size > offset ? (size - offset) / e.RowBytes() : 0;
        return Fail(ErrorCode::kInvalidArgument,
                    path + ": element '" + e.name + "': the header declares " + std::to_string(e.count) +
                        " but the file holds only " + std::to_string(whole) + " (truncated file?)");
      }
      offset += need;
    }
    return {};
  }
  // ASCII: one line per row; count the non-empty lines after the header.
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  uint64_t lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
  uint64_t declared = 0;
  for (const PlyElement& e : h.elements) declared += e.count;
  if (lines < declared) {
    uint64_t before = 0;
    for (const PlyElement& e : h.elements) {
      if (lines < before + e.count)
        return Fail(ErrorCode::kInvalidArgument, path + ": element '" + e.name + "': the header declares " +
                                                     std::to_string(e.count) + " but the data ends after " +
                                                     std::to_string(lines - before) + " (line " +
                                                     std::to_string(lines) + " of the body)");
      before += e.count;
    }
  }
  return {};
}

}  // namespace phenorig::traits
