#include "pcd_reader.hpp"

#include <charconv>
#include <cstring>
#include <string_view>

#include "point_fields.hpp"
#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

constexpr size_t kMaxHeaderBytes = 1 << 16;
constexpr size_t kMaxFields = 1024;
constexpr uint64_t kMaxPointBytes = 1 << 20;  // a point of more than 1 MiB is not a point

enum class Encoding { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PointField> fields;
  uint64_t width = 0, height = 0, points = 0;
  Encoding encoding = Encoding::kAscii;
  size_t data_offset = 0;
  int data_line = 0;
  uint64_t PointBytes() const {
    uint64_t n = 0;
    for (const PointField& f : fields) n += static_cast<uint64_t>(f.bytes) * f.count;
    return n;
  }
};

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool ParseCount(std::string_view s, uint64_t& v) {
  if (s.empty() || s[0] == '-' || s[0] == '+') return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

Result<PcdHeader> ParseHeader(const std::string& path, std::string_view file) {
  if (file.empty()) return Fail(ErrorCode::kInvalidArgument, path + ": the file is empty");
  PcdHeader h;
  int line_no = 0;
  size_t pos = 0;
  auto bad = [&](const std::string& what) {
    return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " + what);
  };
  std::vector<std::string_view> sizes, types, counts;
  bool fields_seen = false, width_seen = false, height_seen = false, points_seen = false;
  while (pos < file.size() && pos < kMaxHeaderBytes) {
    size_t eol = file.find('\n', pos);
    if (eol == std::string_view::npos) eol = file.size();
    const std::string_view line = file.substr(pos, eol - pos);
    pos = std::min(file.size(), eol + 1);
    ++line_no;
    const std::vector<std::string_view> w = Words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string_view key = w[0];
    const std::vector<std::string_view> args(w.begin() + 1, w.end());
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      if (args.empty() || args.size() > kMaxFields) return bad("FIELDS needs 1 to " + std::to_string(kMaxFields) + " names");
      for (std::string_view name : args) {
        for (const PointField& f : h.fields)
          if (f.name == name && name != "_") return bad("two fields named '" + Printable(name) + "'");
        h.fields.push_back({std::string(name), 'f', 4, 1});
      }
      fields_seen = true;
    } else if (key == "SIZE") {
      sizes = args;
    } else if (key == "TYPE") {
      types = args;
    } else if (key == "COUNT") {
      counts = args;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      uint64_t v = 0;
      if (args.size() != 1 || !ParseCount(args[0], v))
        return bad(std::string(key) + " must be one whole number, not '" + Printable(line) + "'");
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
      (key == "WIDTH" ? width_seen : key == "HEIGHT" ? height_seen : points_seen) = true;
    } else if (key == "VIEWPOINT") {
      continue;  // the sensor pose: not applied (PCL does not apply it on reading either)
    } else if (key == "DATA") {
      if (args.size() != 1) return bad("DATA must be ascii, binary or binary_compressed");
      if (args[0] == "ascii") h.encoding = Encoding::kAscii;
      else if (args[0] == "binary") h.encoding = Encoding::kBinary;
      else if (args[0] == "binary_compressed") h.encoding = Encoding::kBinaryCompressed;
      else return bad("DATA must be ascii, binary or binary_compressed, not '" + Printable(args[0]) + "'");
      h.data_offset = pos;
      h.data_line = line_no;
      // The header is complete: check that its lines agree.
      if (!fields_seen) return bad("no FIELDS line before DATA");
      const size_t n = h.fields.size();
      if (sizes.size() != n || types.size() != n || (!counts.empty() && counts.size() != n))
        return bad("FIELDS names " + std::to_string(n) + " fields but SIZE has " + std::to_string(sizes.size()) +
                   ", TYPE " + std::to_string(types.size()) + " and COUNT " +
                   (counts.empty() ? std::string("none") : std::to_string(counts.size())));
      for (size_t f = 0; f < n; ++f) {
        PointField& field = h.fields[f];
        uint64_t size = 0, count = 1;
        if (!ParseCount(sizes[f], size) || (size != 1 && size != 2 && size != 4 && size != 8))
          return bad("field '" + Printable(field.name) + "': SIZE must be 1, 2, 4 or 8, not '" + Printable(sizes[f]) + "'");
        if (types[f] != "I" && types[f] != "U" && types[f] != "F")
          return bad("field '" + Printable(field.name) + "': TYPE must be I, U or F, not '" + Printable(types[f]) + "'");
        if (types[f] == "F" && size != 4 && size != 8)
          return bad("field '" + Printable(field.name) + "': a floating-point field is 4 or 8 bytes, not " + std::to_string(size));
        if (!counts.empty() && (!ParseCount(counts[f], count) || count < 1 || count > kMaxPointBytes))
          return bad("field '" + Printable(field.name) + "': COUNT must be a whole number from 1, not '" + Printable(counts[f]) + "'");
        field.kind = types[f] == "F" ? 'f' : types[f] == "U" ? 'u' : 'i';
        field.bytes = static_cast<int>(size);
        field.count = static_cast<int>(count);
      }
      if (h.PointBytes() > kMaxPointBytes) return bad("a point of " + std::to_string(h.PointBytes()) + " bytes is not plausible");
      if (!width_seen) return bad("no WIDTH line before DATA");
      if (!height_seen) h.height = 1;  // v0.5 files have none
      if (h.width != 0 && h.height > UINT64_MAX / h.width) return bad("WIDTH x HEIGHT overflows");
      if (points_seen && h.points != h.width * h.height)
        return bad("POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT (" + std::to_string(h.width) + " x " +
                   std::to_string(h.height) + ")");
      h.points = h.width * h.height;
      return h;
    } else {
      return bad("not a PCD header line: '" + Printable(line) + "'");
    }
  }
  return Fail(ErrorCode::kInvalidArgument, path + ": the PCD header has no DATA line (truncated, or not a PCD file)");
}

struct RowMajor {
  const uint8_t* base;
  uint64_t stride;
  std::vector<uint64_t> offset;
  const std::vector<PointField>* fields;
  double Value(size_t i, size_t f) const { return DecodeValue(base + i * stride + offset[f], (*fields)[f].kind, (*fields)[f].bytes, false); }
  uint32_t Bits32(size_t i, size_t f) const { return DecodeBits32(base + i * stride + offset[f], false); }
};

// binary_compressed stores each field's values for all points together.
struct FieldMajor {
  const uint8_t* base;
  std::vector<uint64_t> start, step;
  const std::vector<PointField>* fields;
  double Value(size_t i, size_t f) const { return DecodeValue(base + start[f] + i * step[f], (*fields)[f].kind, (*fields)[f].bytes, false); }
  uint32_t Bits32(size_t i, size_t f) const { return DecodeBits32(base + start[f] + i * step[f], false); }
};

struct Parsed {
  std::vector<double> values;  // the first value of each field, per point
  size_t width;
  double Value(size_t i, size_t f) const { return values[i * width + f]; }
  uint32_t Bits32(size_t i, size_t f) const {
    const double v = Value(i, f);
    if (v >= 0 && v <= 4294967295.0 && v == static_cast<double>(static_cast<uint32_t>(v))) return static_cast<uint32_t>(v);
    const float as_float = static_cast<float>(v);
    uint32_t bits;
    std::memcpy(&bits, &as_float, 4);
    return bits;
  }
};

bool TrailingIsSpace(std::string_view file, size_t from) {
  for (size_t i = from; i < file.size(); ++i) {
    const char c = file[i];
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return false;
  }
  return true;
}

Result<Cloud> ReadAscii(const std::string& path, std::string_view file, const PcdHeader& h) {
  const std::string_view text = file;
  uint64_t tokens_per_point = 0;
  for (const PointField& f : h.fields) tokens_per_point += f.count;
  // Each value takes at least a character and a separator: only what the file can hold is
  // reserved, and a count beyond it is found where the data ends.
  const uint64_t can_hold = (text.size() - h.data_offset + 1) / (2 * tokens_per_point);
  Parsed rows{{}, h.fields.size()};
  rows.values.reserve(std::min(h.points, can_hold) * h.fields.size());
  size_t pos = h.data_offset;
  int line_no = h.data_line;
  for (uint64_t i = 0; i < h.points; ++i) {
    size_t end = 0;
    for (;;) {
      if (pos >= text.size())
        return Fail(ErrorCode::kInvalidArgument, path + ": the header declares " + std::to_string(h.points) +
                                                     " points but the data ends after " + std::to_string(i) +
                                                     " (truncated file?)");
      end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      ++line_no;
      if (text.substr(pos, end - pos).find_first_not_of(" \t\r") != std::string_view::npos) break;
      pos = end + 1;
    }
    const std::string_view line = text.substr(pos, end - pos);
    pos = std::min(text.size(), end + 1);
    const std::vector<std::string_view> w = Words(line);
    if (w.size() != tokens_per_point)
      return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " + std::to_string(w.size()) +
                                                   " values where the header declares " + std::to_string(tokens_per_point));
    size_t t = 0;
    for (const PointField& f : h.fields) {
      for (int k = 0; k < f.count; ++k, ++t) {
        double v = 0;
        const std::string_view s = w[t];
        const char* first = s.data() + (s[0] == '+' ? 1 : 0);
        const auto [stop, ec] = std::from_chars(first, s.data() + s.size(), v);
        if (ec != std::errc() || stop != s.data() + s.size())
          return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": field '" + Printable(f.name) +
                                                       "': '" + Printable(s) + "' is not a number");
        if (k == 0) rows.values.push_back(v);
      }
    }
  }
  if (!TrailingIsSpace(file, pos))
    return Fail(ErrorCode::kInvalidArgument, path + ": data continues after the " + std::to_string(h.points) +
                                                 " points the header declares");
  return AssembleCloud(path, h.fields, h.points, rows);
}

}  // namespace

bool LzfDecompress(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size) {
  size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const size_t len = ctrl + 1;
      if (in_size - ip < len || out_size - op < len) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len, op += len;
      continue;
    }
    size_t len = ctrl >> 5;  // a back reference: length - 2 in the top three bits (7: one more byte)
    if (len == 7) {
      if (ip >= in_size) return false;
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) return false;
    const size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
    if (back > op || out_size - op < len) return false;
    for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap itself
  }
  return op == out_size;
}

Result<Cloud> ParsePcd(const std::string& path, std::string_view file) {
  auto header = ParseHeader(path, file);
  if (!header) return tl::unexpected(header.error());
  const PcdHeader& h = *header;
  if (h.encoding == Encoding::kAscii) return ReadAscii(path, file, h);

  const uint64_t point_bytes = h.PointBytes();
  const size_t left = file.size() - h.data_offset;
  const uint8_t* data = reinterpret_cast<const uint8_t*>(file.data()) + h.data_offset;
  std::vector<uint64_t> offset;
  for (uint64_t o = 0; const PointField& f : h.fields) offset.push_back(o), o += static_cast<uint64_t>(f.bytes) * f.count;
  if (h.encoding == Encoding::kBinary) {
    if (h.points > left / point_bytes)
      return Fail(ErrorCode::kInvalidArgument, path + ": the header declares " + std::to_string(h.points) +
                                                   " points of " + std::to_string(point_bytes) + " bytes but the file holds " +
                                                   std::to_string(left / point_bytes) + " (truncated file?)");
    if (!TrailingIsSpace(file, h.data_offset + h.points * point_bytes))
      return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(left - h.points * point_bytes) +
                                                   " bytes follow the points the header declares");
    return AssembleCloud(path, h.fields, h.points, RowMajor{data, point_bytes, offset, &h.fields});
  }
  // binary_compressed: compressed size, uncompressed size (little-endian uint32), LZF data.
  if (left < 8)
    return Fail(ErrorCode::kInvalidArgument, path + ": DATA binary_compressed has no size words (truncated file?)");
  const uint32_t compressed = DecodeBits32(data, false), uncompressed = DecodeBits32(data + 4, false);
  if (h.points > UINT32_MAX / point_bytes || uncompressed != h.points * point_bytes)
    return Fail(ErrorCode::kInvalidArgument, path + ": the compressed data unpacks to " + std::to_string(uncompressed) +
                                                 " bytes, but " + std::to_string(h.points) + " points of " +
                                                 std::to_string(point_bytes) + " bytes need " +
                                                 (h.points > UINT32_MAX / point_bytes ? std::string("more than 4 GiB")
                                                                                      : std::to_string(h.points * point_bytes)));
  if (compressed == 0 && uncompressed > 0)
    return Fail(ErrorCode::kInvalidArgument, path + ": DATA binary_compressed holds no data (its compressed size is 0)");
  if (compressed > left - 8)
    return Fail(ErrorCode::kInvalidArgument, path + ": the compressed data is " + std::to_string(compressed) +
                                                 " bytes but the file holds " + std::to_string(left - 8) + " (truncated file?)");
  // LZF expands at most 264 bytes per 2-byte reference: a larger claim is a lie, refused before
  // it sizes a buffer.
  if (uncompressed > 132ull * compressed + 64)
    return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(compressed) +
                                                 " compressed bytes cannot unpack to " + std::to_string(uncompressed));
  std::vector<uint8_t> unpacked(uncompressed);
  if (uncompressed > 0 && !LzfDecompress(data + 8, compressed, unpacked.data(), unpacked.size()))
    return Fail(ErrorCode::kInvalidArgument, path + ": the compressed data is corrupt (it does not unpack to the " +
                                                 std::to_string(uncompressed) + " bytes declared)");
  FieldMajor rows{unpacked.data(), {}, {}, &h.fields};
  for (uint64_t start = 0; const PointField& f : h.fields) {
    const uint64_t step = static_cast<uint64_t>(f.bytes) * f.count;
    rows.start.push_back(start);
    rows.step.push_back(step);
    start += step * h.points;
  }
  return AssembleCloud(path, h.fields, h.points, rows);
}

}  // namespace phenorig::traits
