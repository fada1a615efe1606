#include "ply_header.hpp"

#include <charconv>
#include <set>

#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

// A header this long is not a point cloud's: stop before reading a binary file as text.
constexpr size_t kMaxHeaderBytes = 1 << 20;
constexpr size_t kMaxProperties = 4096;

struct Type {
  char kind;
  int bytes;
};

bool TypeOf(std::string_view t, Type& out) {
  static constexpr std::pair<std::string_view, Type> kTypes[] = {
      {"char", {'i', 1}},   {"int8", {'i', 1}},    {"uchar", {'u', 1}}, {"uint8", {'u', 1}},  {"short", {'i', 2}},
      {"int16", {'i', 2}},  {"ushort", {'u', 2}},  {"uint16", {'u', 2}}, {"int", {'i', 4}},   {"int32", {'i', 4}},
      {"uint", {'u', 4}},   {"uint32", {'u', 4}},  {"float", {'f', 4}}, {"float32", {'f', 4}}, {"double", {'f', 8}},
      {"float64", {'f', 8}}};
  for (const auto& [name, type] : kTypes)
    if (t == name) return out = type, true;
  return false;
}

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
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

Result<PlyHeader> ParsePlyHeader(const std::string& path, std::string_view file) {
  if (file.empty()) return Fail(ErrorCode::kInvalidArgument, path + ": the file is empty");
  PlyHeader h;
  int line_no = 0;
  size_t pos = 0;
  auto bad = [&](const std::string& what) {
    return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " + what);
  };
  bool format_seen = false;
  size_t properties = 0;
  std::set<std::string> names;
  while (pos < file.size() && pos < kMaxHeaderBytes) {
    const size_t eol = file.find('\n', pos);
    if (eol == std::string_view::npos) break;
    std::string_view line = file.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::vector<std::string_view> w = Words(line);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") return bad("not a PLY file (the first line is not 'ply')");
      continue;
    }
    // The CRS of a field cloud rides in a comment, which other readers skip.
    if (w.size() >= 3 && w[0] == "comment" && w[1] == "crs") h.crs = std::string(line.substr(line.find("crs") + 4));
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (format_seen) return bad("a second 'format' line");
      if (w.size() != 3) return bad("expected 'format ascii|binary_little_endian|binary_big_endian 1.0', not '" + Printable(line) + "'");
      if (w[1] == "ascii") h.format = PlyHeader::Format::kAscii;
      else if (w[1] == "binary_little_endian") h.format = PlyHeader::Format::kBinaryLittleEndian;
      else if (w[1] == "binary_big_endian") h.format = PlyHeader::Format::kBinaryBigEndian;
      else return bad("unknown PLY format '" + Printable(w[1]) + "'");
      format_seen = true;
    } else if (w[0] == "element") {
      PlyElement e;
      e.header_line = line_no;
      if (w.size() != 3) return bad("expected 'element NAME COUNT', not '" + Printable(line) + "'");
      e.name = std::string(w[1]);
      const auto [end, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || end != w[2].data() + w[2].size() || w[2][0] == '-' || w[2][0] == '+')
        return bad("element '" + Printable(e.name) + "' has no valid count ('" + Printable(w[2]) +
                   "'): a count is a whole number, 0 or more");
      for (const PlyElement& other : h.elements)
        if (other.name == e.name) return bad("a second element '" + Printable(e.name) + "'");
      h.elements.push_back(std::move(e));
      names.clear();
    } else if (w[0] == "property") {
      if (h.elements.empty()) return bad("a property before any element");
      if (++properties > kMaxProperties) return bad("more than " + std::to_string(kMaxProperties) + " properties");
      PlyProperty p;
      Type value{}, count{};
      if (w.size() == 5 && w[1] == "list") {
        if (!TypeOf(w[2], count) || count.kind == 'f' || !TypeOf(w[3], value))
          return bad("unknown list types '" + Printable(w[2]) + " " + Printable(w[3]) +
                     "' (the count is an integer type, the items any PLY type)");
        p.list = true;
        p.count_kind = count.kind;
        p.count_bytes = count.bytes;
        p.name = std::string(w[4]);
      } else if (w.size() == 3 && w[1] != "list") {
        if (!TypeOf(w[1], value)) return bad("unknown property type '" + Printable(w[1]) + "' for '" + Printable(w[2]) + "'");
        p.name = std::string(w[2]);
      } else {
        return bad("expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME', not '" + Printable(line) + "'");
      }
      p.kind = value.kind;
      p.bytes = value.bytes;
      if (!names.insert(p.name).second)
        return bad("element '" + Printable(h.elements.back().name) + "' has two properties named '" + Printable(p.name) + "'");
      h.elements.back().properties.push_back(std::move(p));
    } else if (w[0] == "end_header") {
      if (!format_seen) return bad("no 'format' line in the header");
      for (const PlyElement& e : h.elements)
        if (e.properties.empty() && e.count > 0)
          return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(e.header_line) + ": element '" +
                                                       Printable(e.name) + "' has rows but no properties");
      h.data_offset = pos;
      return h;
    } else {
      return bad("unexpected header line '" + Printable(line) + "'");
    }
  }
  if (file.substr(0, 3) != "ply") return Fail(ErrorCode::kInvalidArgument, path + ": not a PLY file (it does not start with 'ply')");
  return Fail(ErrorCode::kInvalidArgument, path + ": the PLY header has no end_header line (truncated, or not a PLY file)");
}

}  // namespace phenorig::traits
