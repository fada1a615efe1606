#include "ply_binary.hpp"

#include "field_names.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <functional>
#include <memory>

namespace phenorig::traits {

namespace {

// One property's decoder: where it sits in the record and how to read it as double.
struct Column {
  size_t offset;
  int bytes;
  char kind;  // 'i' signed, 'u' unsigned, 'f' float
};

Column ColumnOf(const PlyProperty& p, size_t offset) {
  const std::string& t = p.type;
  const char kind = (t == "float" || t == "double" || t == "float32" || t == "float64") ? 'f'
                    : (t[0] == 'u') ? 'u' : 'i';
  return {offset, p.bytes, kind};
}

double Decode(const uint8_t* record, const Column& c, bool swap) {
  uint8_t raw[8];
  std::memcpy(raw, record + c.offset, static_cast<size_t>(c.bytes));
  if (swap) std::reverse(raw, raw + c.bytes);
  switch (c.kind) {
    case 'f':
      if (c.bytes == 4) {
        float f;
        std::memcpy(&f, raw, 4);
        return f;
      } else {
        double d;
        std::memcpy(&d, raw, 8);
        return d;
      }
    case 'u':
      switch (c.bytes) {
        case 1: return raw[0];
        case 2: { uint16_t v; std::memcpy(&v, raw, 2); return v; }
        default: { uint32_t v; std::memcpy(&v, raw, 4); return v; }
      }
    default:
      switch (c.bytes) {
        case 1: return static_cast<int8_t>(raw[0]);
        case 2: { int16_t v; std::memcpy(&v, raw, 2); return v; }
        default: { int32_t v; std::memcpy(&v, raw, 4); return v; }
      }
  }
}

}  // namespace

bool BinaryPlyFastPath(const PlyHeader& h) {
  return h.format != PlyHeader::Format::kAscii && !h.elements.empty() && h.elements[0].name == "vertex" &&
         h.elements[0].FixedSize();
}

Result<Cloud> ReadBinaryPly(const std::string& path, const PlyHeader& h) {
  const PlyElement& vertex = h.elements[0];
  const size_t stride = vertex.RowBytes(), n = vertex.count;
  // The file mapped, not read: the page cache's pages are the buffer, so there is no copy and no
  // fresh memory to fault in (0.2 s -> 0.05 s for a 28 MB cloud on the build machine).
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Fail(ErrorCode::kIo, path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  const bool sized = fstat(fd, &st) == 0;
  const size_t file_bytes = sized ? static_cast<size_t>(st.st_size) : 0;
  if (!sized || file_bytes < h.data_offset + stride * n) {
    close(fd);
    return Fail(ErrorCode::kInvalidArgument, path + ": element 'vertex': the data ends early (truncated file?)");
  }
  void* mapped = mmap(nullptr, file_bytes, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  close(fd);
  if (mapped == MAP_FAILED) return Fail(ErrorCode::kIo, path + ": cannot map (" + std::strerror(errno) + ")");
  const std::unique_ptr<void, std::function<void(void*)>> unmap(mapped, [file_bytes](void* p) { munmap(p, file_bytes); });
  struct View {
    const uint8_t* p;
    const uint8_t* data() const { return p; }
  } data{static_cast<const uint8_t*>(mapped) + h.data_offset};

  std::map<std::string, Column> columns;
  size_t offset = 0;
  for (const PlyProperty& p : vertex.properties) {
    columns.emplace(p.name, ColumnOf(p, offset));
    offset += static_cast<size_t>(p.bytes);
  }
  auto find = [&](const auto& alternatives) -> const Column* {
    for (const char* name : alternatives)
      if (auto it = columns.find(name); it != columns.end()) return &it->second;
    return nullptr;
  };
  const Column *x = find(names::kX), *y = find(names::kY), *z = find(names::kZ);
  if (x == nullptr || y == nullptr || z == nullptr)
    return Fail(ErrorCode::kInvalidArgument, path + ": the points have no x, y and z properties");
  const bool swap = h.format == PlyHeader::Format::kBinaryBigEndian;
  const bool float_xyz = !swap && x->kind == 'f' && x->bytes == 4 && y->bytes == 4 && z->bytes == 4 && y->kind == 'f' && z->kind == 'f';
  Cloud c;
  c.xyz.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* r = data.data() + i * stride;
    if (float_xyz) {
      std::memcpy(&c.xyz[i].x(), r + x->offset, 4);
      std::memcpy(&c.xyz[i].y(), r + y->offset, 4);
      std::memcpy(&c.xyz[i].z(), r + z->offset, 4);
    } else {
      c.xyz[i] = Eigen::Vector3d(Decode(r, *x, swap), Decode(r, *y, swap), Decode(r, *z, swap)).cast<float>();
    }
  }
  const Column *red = find(names::kRed), *green = find(names::kGreen), *blue = find(names::kBlue);
  if (red && green && blue) {
    c.rgb.resize(n);
    const bool bytes = red->bytes == 1 && green->bytes == 1 && blue->bytes == 1;
    for (size_t i = 0; i < n && bytes; ++i) {
      const uint8_t* r = data.data() + i * stride;
      c.rgb[i] = {r[red->offset], r[green->offset], r[blue->offset]};
    }
    for (size_t i = 0; i < n && !bytes; ++i) {
      const uint8_t* r = data.data() + i * stride;
      c.rgb[i] = {static_cast<uint8_t>(Decode(r, *red, swap)), static_cast<uint8_t>(Decode(r, *green, swap)),
                  static_cast<uint8_t>(Decode(r, *blue, swap))};
    }
  }
  if (!(red && green && blue))
    if (const Column* packed = find(names::kPackedColour); packed != nullptr && packed->bytes == 4) {
      // PCL's packed colour (0x00RRGGBB in a 4-byte field), as the PCL path reads it too.
      c.rgb.resize(n);
      for (size_t i = 0; i < n; ++i) {
        uint8_t raw[4];
        std::memcpy(raw, data.data() + i * stride + packed->offset, 4);
        if (swap) std::reverse(raw, raw + 4);
        uint32_t v;
        std::memcpy(&v, raw, 4);
        c.rgb[i] = {static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
      }
    }
  const Column *nx = find(names::kNormalX), *ny = find(names::kNormalY), *nz = find(names::kNormalZ);
  if (nx && ny && nz) {
    c.normals.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const uint8_t* r = data.data() + i * stride;
      c.normals[i] = Eigen::Vector3d(Decode(r, *nx, swap), Decode(r, *ny, swap), Decode(r, *nz, swap)).cast<float>();
    }
  }
  for (const PlyProperty& p : vertex.properties) {
    if (names::IsMapped(p.name)) continue;
    const Column& col = columns.at(p.name);
    std::vector<float>& v = c.scalars[p.name];
    v.resize(n);
    if (!swap && col.kind == 'f' && col.bytes == 4) {  // the common case, without the general decoder
      for (size_t i = 0; i < n; ++i) std::memcpy(&v[i], data.data() + i * stride + col.offset, 4);
      continue;
    }
    for (size_t i = 0; i < n; ++i) v[i] = static_cast<float>(Decode(data.data() + i * stride, col, swap));
  }
  return c;
}

}  // namespace phenorig::traits
