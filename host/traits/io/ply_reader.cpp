#include "ply_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <string_view>

#include "ply_header.hpp"
#include "point_fields.hpp"
#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

std::vector<PointField> FieldsOf(const PlyElement& e) {
  std::vector<PointField> fields;
  for (const PlyProperty& p : e.properties) fields.push_back({p.name, p.kind, p.bytes, p.list ? 0 : 1});
  return fields;
}

// Binary rows: a fixed-size element's fields sit at the same offsets in every row; an element
// with lists has its scalar fields' offsets found row by row.
struct BinaryRows {
  const uint8_t* base;
  std::vector<size_t> row_offset;     // empty: rows of `stride` bytes from base
  size_t stride = 0;
  std::vector<size_t> field_offset;   // within a row, per field
  std::vector<std::vector<size_t>> list_field_offset;  // rows with lists: per row, per field
  const std::vector<PointField>* fields;
  bool swap;
  const uint8_t* At(size_t i, size_t f) const {
    if (list_field_offset.empty()) return base + i * stride + field_offset[f];
    return base + list_field_offset[i][f];
  }
  double Value(size_t i, size_t f) const { return DecodeValue(At(i, f), (*fields)[f].kind, (*fields)[f].bytes, swap); }
  uint32_t Bits32(size_t i, size_t f) const { return DecodeBits32(At(i, f), swap); }
};

// ASCII rows parsed into one double per scalar field (list fields hold NaN).
struct AsciiRows {
  std::vector<double> values;
  size_t width;
  double Value(size_t i, size_t f) const { return values[i * width + f]; }
  uint32_t Bits32(size_t i, size_t f) const {
    const double v = Value(i, f);
    if (v >= 0 && v <= 4294967295.0 && v == static_cast<double>(static_cast<uint32_t>(v))) return static_cast<uint32_t>(v);
    const float as_float = static_cast<float>(v);  // a packed colour written as the float it is
    uint32_t bits;
    std::memcpy(&bits, &as_float, 4);
    return bits;
  }
};

bool IsFaceIndexList(const PlyProperty& p) { return p.list && (p.name == "vertex_indices" || p.name == "vertex_index"); }

bool IsSpace(uint8_t c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

class Reader {
 public:
  Reader(const std::string& path, std::string_view file, const PlyHeader& h, PlyFaces* faces)
      : path_(path), file_(file), data_(reinterpret_cast<const uint8_t*>(file.data())), h_(h), faces_(faces) {}

  Result<Cloud> Run() {
    pos_ = h_.data_offset;
    for (size_t i = 0; i < pos_; ++i) line_ += data_[i] == '\n';
    const bool ascii = h_.format == PlyHeader::Format::kAscii;
    std::optional<Result<Cloud>> cloud;
    for (const PlyElement& e : h_.elements) {
      const bool vertex = e.name == "vertex" && !cloud;
      auto read = ascii ? Ascii(e, vertex) : Binary(e, vertex);
      if (!read) return tl::unexpected(read.error());
      if (vertex) cloud = std::move(*read);
    }
    if (!cloud) return Fail(ErrorCode::kInvalidArgument, path_ + ": no 'vertex' element in the PLY header");
    if (faces_)
      for (size_t t = 0; t < faces_->triangles.size(); ++t)
        for (uint32_t v : faces_->triangles[t])
          if (v >= (*cloud)->size())
            return Fail(ErrorCode::kInvalidArgument, path_ + ": face triangle " + std::to_string(t) + " names vertex " +
                                                         std::to_string(v) + " but there are " +
                                                         std::to_string((*cloud)->size()) + " vertices");
    size_t extra = 0;
    for (size_t i = pos_; i < file_.size(); ++i) extra += !IsSpace(data_[i]);
    if (extra > 0)
      return Fail(ErrorCode::kInvalidArgument,
                  path_ + ": " + std::to_string(file_.size() - pos_) + " bytes follow the last element ('" +
                      Printable(h_.elements.back().name) + "'): the body does not match its header");
    return std::move(*cloud);
  }

 private:
  Result<Cloud> Truncated(const PlyElement& e, uint64_t rows_read) const {
    return Fail(ErrorCode::kInvalidArgument, path_ + ": element '" + Printable(e.name) + "': the header declares " +
                                                 std::to_string(e.count) + " rows but the file holds only " +
                                                 std::to_string(rows_read) + " (truncated file?)");
  }

  Result<Cloud> Binary(const PlyElement& e, bool vertex) {
    const bool swap = h_.format == PlyHeader::Format::kBinaryBigEndian;
    const size_t left = file_.size() - pos_;
    const std::vector<PointField> fields = FieldsOf(e);
    BinaryRows rows{data_ + pos_, {}, 0, {}, {}, &fields, swap};
    if (e.count == 0) return vertex ? AssembleCloud(path_, fields, 0, rows) : Cloud{};
    if (e.FixedSize()) {
      const uint64_t row = e.RowBytes();
      if (e.count > left / row) return Truncated(e, left / row);
      size_t offset = 0;
      for (const PlyProperty& p : e.properties) rows.field_offset.push_back(offset), offset += p.bytes;
      rows.stride = row;
      pos_ += e.count * row;
      return vertex ? AssembleCloud(path_, fields, e.count, rows) : Cloud{};
    }
    // Rows with lists: each row is at least one byte, so a count the file cannot hold is found
    // within the file's size in steps, before anything proportional to it is allocated.
    uint64_t min_row = 0;
    for (const PlyProperty& p : e.properties) min_row += p.list ? p.count_bytes : p.bytes;
    if (e.count > left / min_row) return Truncated(e, left / min_row);
    if (vertex) rows.list_field_offset.reserve(e.count);
    const bool face = WantsFaces(e);
    size_t p = pos_;
    for (uint64_t r = 0; r < e.count; ++r) {
      std::vector<size_t> offsets;
      FaceRow row;
      for (const PlyProperty& prop : e.properties) {
        if (vertex) offsets.push_back(p - pos_);
        if (!prop.list) {
          if (file_.size() - p < static_cast<size_t>(prop.bytes)) return Truncated(e, r);
          if (face) row.scalars.emplace_back(prop.name, DecodeValue(data_ + p, prop.kind, prop.bytes, swap));
          p += prop.bytes;
          continue;
        }
        if (file_.size() - p < static_cast<size_t>(prop.count_bytes)) return Truncated(e, r);
        const double n = DecodeValue(data_ + p, prop.count_kind, prop.count_bytes, swap);
        p += prop.count_bytes;
        if (n < 0)
          return Fail(ErrorCode::kInvalidArgument, path_ + ": element '" + Printable(e.name) + "' row " + std::to_string(r) +
                                                       ": list '" + Printable(prop.name) + "' has a negative length");
        const auto items = static_cast<uint64_t>(n);
        if (items > (file_.size() - p) / prop.bytes) return Truncated(e, r);
        if (face && IsFaceIndexList(prop))
          for (uint64_t k = 0; k < items; ++k) row.indices.push_back(DecodeValue(data_ + p + k * prop.bytes, prop.kind, prop.bytes, swap));
        p += items * prop.bytes;
      }
      if (vertex) rows.list_field_offset.push_back(std::move(offsets));
      if (face)
        if (auto ok = AddFace(e, r, row); !ok) return tl::unexpected(ok.error());
    }
    pos_ = p;
    return vertex ? AssembleCloud(path_, fields, e.count, rows) : Cloud{};
  }

  // One row per line; blank lines are skipped.
  Result<Cloud> Ascii(const PlyElement& e, bool vertex) {
    const std::string_view text = file_;
    const std::vector<PointField> fields = FieldsOf(e);
    AsciiRows rows{{}, fields.size()};
    if (e.count == 0) return vertex ? AssembleCloud(path_, fields, 0, rows) : Cloud{};
    // Each value takes at least a character and a separator: a count beyond that is a lie, found
    // row by row below; only what the file can hold is reserved.
    const uint64_t can_hold = (text.size() - pos_ + 1) / (2 * e.properties.size());
    if (vertex) rows.values.reserve(std::min(e.count, can_hold) * fields.size());
    const bool face = WantsFaces(e);
    for (uint64_t r = 0; r < e.count; ++r) {
      FaceRow row;
      // The next non-blank line.
      size_t end = pos_;
      for (;;) {
        if (pos_ >= text.size()) return Truncated(e, r);
        end = text.find('\n', pos_);
        if (end == std::string_view::npos) end = text.size();
        if (text.substr(pos_, end - pos_).find_first_not_of(" \t\r") != std::string_view::npos) break;
        pos_ = end + 1;
        ++line_;
      }
      ++line_;
      const std::string_view line = text.substr(pos_, end - pos_);
      pos_ = std::min(text.size(), end + 1);
      size_t at = 0;
      auto next = [&](double& v) {
        while (at < line.size() && (line[at] == ' ' || line[at] == '\t' || line[at] == '\r')) ++at;
        const size_t start = at;
        while (at < line.size() && line[at] != ' ' && line[at] != '\t' && line[at] != '\r') ++at;
        if (at == start) return false;
        const char* first = line.data() + start + (line[start] == '+' ? 1 : 0);
        const auto [stop, ec] = std::from_chars(first, line.data() + at, v);
        return ec == std::errc() && stop == line.data() + at;
      };
      auto bad_row = [&](const std::string& what) {
        return Fail(ErrorCode::kInvalidArgument, path_ + ":" + std::to_string(line_) + " (element '" +
                                                     Printable(e.name) + "' row " + std::to_string(r) + "): " + what);
      };
      for (size_t f = 0; f < e.properties.size(); ++f) {
        const PlyProperty& prop = e.properties[f];
        double v = 0;
        if (!next(v)) return bad_row("'" + Printable(prop.name) + "' is missing or not a number: '" + Printable(line) + "'");
        if (prop.list) {
          if (!(v >= 0 && v <= static_cast<double>(line.size())) || v != static_cast<double>(static_cast<uint64_t>(v)))
            return bad_row("list '" + Printable(prop.name) + "' has a bad length '" + Printable(line) + "'");
          for (auto items = static_cast<uint64_t>(v); items > 0; --items) {
            double item = 0;
            if (!next(item)) return bad_row("list '" + Printable(prop.name) + "' has fewer items than its length says");
            if (face && IsFaceIndexList(prop)) row.indices.push_back(item);
          }
          v = std::nan("");
        } else if (face) {
          row.scalars.emplace_back(prop.name, v);
        }
        if (vertex) rows.values.push_back(v);
      }
      while (at < line.size() && (line[at] == ' ' || line[at] == '\t' || line[at] == '\r')) ++at;
      if (at < line.size()) {
        return bad_row("more values than the header's " + std::to_string(e.properties.size()) + " properties: '" +
                       Printable(line) + "'");
      }
      if (face)
        if (auto ok = AddFace(e, r, row); !ok) return tl::unexpected(ok.error());
    }
    return vertex ? AssembleCloud(path_, fields, e.count, rows) : Cloud{};
  }

  // One row of the face element: its vertex indices and its scalar properties.
  struct FaceRow {
    std::vector<double> indices;
    std::vector<std::pair<std::string, double>> scalars;
  };

  bool WantsFaces(const PlyElement& e) const {
    if (!faces_ || e.name != "face") return false;
    for (const PlyProperty& p : e.properties)
      if (IsFaceIndexList(p)) return true;
    return false;
  }

  // A polygon of n vertices becomes the n - 2 triangles of a fan; fewer than 3 vertices, none.
  Result<void> AddFace(const PlyElement& e, uint64_t r, const FaceRow& row) {
    for (double v : row.indices)
      if (!(v >= 0 && v < 4294967295.0) || v != std::floor(v))
        return Fail(ErrorCode::kInvalidArgument, path_ + ": element '" + Printable(e.name) + "' row " + std::to_string(r) +
                                                     ": vertex index " + std::to_string(v) + " is not a vertex number");
    for (size_t k = 2; k < row.indices.size(); ++k) {
      faces_->triangles.push_back({static_cast<uint32_t>(row.indices[0]), static_cast<uint32_t>(row.indices[k - 1]),
                                   static_cast<uint32_t>(row.indices[k])});
      for (const auto& [name, value] : row.scalars) faces_->scalars[name].push_back(value);
    }
    return {};
  }

  const std::string& path_;
  std::string_view file_;
  const uint8_t* data_;
  const PlyHeader& h_;
  PlyFaces* faces_;
  size_t pos_ = 0;
  uint64_t line_ = 0;
};

}  // namespace

Result<Cloud> ParsePly(const std::string& name, std::string_view bytes, PlyFaces* faces) {
  auto header = ParsePlyHeader(name, bytes);
  if (!header) return tl::unexpected(header.error());
  auto cloud = Reader(name, bytes, *header, faces).Run();
  if (cloud) cloud->crs = header->crs;
  return cloud;
}

}  // namespace phenorig::traits
