#include "cloud_io.hpp"

#include <fcntl.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "field_names.hpp"
#include "ply_binary.hpp"
#include "ply_header.hpp"
#include "text_cloud.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::traits {

namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// One field of a PCLPointCloud2 read as double, whatever its stored type.
class FieldReader {
 public:
  FieldReader(const pcl::PCLPointCloud2& c, const pcl::PCLPointField& f) : cloud_(c), field_(f) {}
  double At(size_t i) const {
    const uint8_t* p = cloud_.data.data() + i * cloud_.point_step + field_.offset;
    switch (field_.datatype) {
      case pcl::PCLPointField::INT8: return *reinterpret_cast<const int8_t*>(p);
      case pcl::PCLPointField::UINT8: return *p;
      case pcl::PCLPointField::INT16: return Load<int16_t>(p);
      case pcl::PCLPointField::UINT16: return Load<uint16_t>(p);
      case pcl::PCLPointField::INT32: return Load<int32_t>(p);
      case pcl::PCLPointField::UINT32: return Load<uint32_t>(p);
      case pcl::PCLPointField::FLOAT32: return Load<float>(p);
      case pcl::PCLPointField::FLOAT64: return Load<double>(p);
      default: return std::nan("");
    }
  }
  uint32_t Bits32(size_t i) const { return Load<uint32_t>(cloud_.data.data() + i * cloud_.point_step + field_.offset); }

 private:
  template <class T>
  static T Load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  const pcl::PCLPointCloud2& cloud_;
  const pcl::PCLPointField& field_;
};

template <size_t N>
const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& c, const std::array<const char*, N>& names) {
  for (const char* n : names)
    for (const auto& f : c.fields)
      if (f.name == n) return &f;
  return nullptr;
}

Result<Cloud> Convert(const std::string& path, const pcl::PCLPointCloud2& c) {
  const size_t n = static_cast<size_t>(c.width) * c.height;
  const auto* fx = FindField(c, names::kX);
  const auto* fy = FindField(c, names::kY);
  const auto* fz = FindField(c, names::kZ);
  if (fx == nullptr || fy == nullptr || fz == nullptr)
    return Fail(ErrorCode::kInvalidArgument, path + ": the points have no x, y and z properties");
  Cloud cloud;
  cloud.xyz.resize(n);
  const FieldReader x(c, *fx), y(c, *fy), z(c, *fz);
  for (size_t i = 0; i < n; ++i) cloud.xyz[i] = Eigen::Vector3d(x.At(i), y.At(i), z.At(i)).cast<float>();

  if (const auto* packed = FindField(c, names::kPackedColour)) {
    const FieldReader f(c, *packed);
    cloud.rgb.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t v = f.Bits32(i);
      cloud.rgb[i] = {static_cast<uint8_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
    }
  } else if (const auto* r = FindField(c, names::kRed)) {
    const auto* g = FindField(c, names::kGreen);
    const auto* b = FindField(c, names::kBlue);
    if (g != nullptr && b != nullptr) {
      const FieldReader fr(c, *r), fg(c, *g), fb(c, *b);
      cloud.rgb.resize(n);
      for (size_t i = 0; i < n; ++i)
        cloud.rgb[i] = {static_cast<uint8_t>(fr.At(i)), static_cast<uint8_t>(fg.At(i)), static_cast<uint8_t>(fb.At(i))};
    }
  }
  const auto* nx = FindField(c, names::kNormalX);
  const auto* ny = FindField(c, names::kNormalY);
  const auto* nz = FindField(c, names::kNormalZ);
  if (nx != nullptr && ny != nullptr && nz != nullptr) {
    const FieldReader a(c, *nx), b(c, *ny), d(c, *nz);
    cloud.normals.resize(n);
    for (size_t i = 0; i < n; ++i) cloud.normals[i] = Eigen::Vector3d(a.At(i), b.At(i), d.At(i)).cast<float>();
  }
  for (const auto& f : c.fields) {
    const bool known = names::IsMapped(f.name);
    if (known || f.count != 1) continue;
    const FieldReader r(c, f);
    std::vector<float>& values = cloud.scalars[f.name];
    values.resize(n);
    for (size_t i = 0; i < n; ++i) values[i] = static_cast<float>(r.At(i));
  }

  return cloud;
}

// What every reader does last: non-finite coordinates dropped (or refused), emptiness refused.
Result<Cloud> Finish(const std::string& path, Cloud cloud, const ReadOptions& opts, ReadReport* report) {
  const size_t n = cloud.size();
  std::vector<bool> keep(n, true);
  size_t bad = 0, first_bad = 0;
  for (size_t i = 0; i < n; ++i)
    if (!cloud.xyz[i].allFinite()) {
      if (bad++ == 0) first_bad = i;
      keep[i] = false;
    }
  if (bad > 0 && !opts.drop_non_finite)
    return Fail(ErrorCode::kInvalidArgument, path + ": " + std::to_string(bad) +
                                                 " points have NaN or infinite coordinates (the first is point " +
                                                 std::to_string(first_bad) + "); allow dropping them to go on");
  if (bad > 0) cloud.Filter(keep);
  if (cloud.empty()) return Fail(ErrorCode::kInvalidArgument, path + ": the cloud has no points");
  if (report != nullptr) *report = {n, bad};
  return cloud;
}

}  // namespace

Result<Cloud> ReadCloud(const std::string& path, const ReadOptions& options, ReadReport* report) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our messages, not PCL's console lines
  if (!std::filesystem::exists(path)) return Fail(ErrorCode::kIo, path + ": no such file");
  const std::string ext = Extension(path);
  pcl::PCLPointCloud2 blob;
  if (ext == ".ply") {
    auto header = ReadPlyHeader(path);
    if (!header) return tl::unexpected(header.error());
    bool has_vertex = false;
    for (const PlyElement& e : header->elements) has_vertex = has_vertex || e.name == "vertex";
    if (!has_vertex) return Fail(ErrorCode::kInvalidArgument, path + ": no 'vertex' element in the PLY header");
    if (auto body = CheckPlyBody(path, *header); !body) return tl::unexpected(body.error());
    if (BinaryPlyFastPath(*header)) {
      auto cloud = ReadBinaryPly(path, *header);
      if (!cloud) return cloud;
      return Finish(path, std::move(*cloud), options, report);
    }
    pcl::PLYReader reader;
    if (reader.read(path, blob) < 0)
      return Fail(ErrorCode::kInvalidArgument, path + ": PCL could not parse the PLY data (malformed values?)");
  } else if (ext == ".pcd") {
    pcl::PCDReader reader;
    if (reader.read(path, blob) < 0)
      return Fail(ErrorCode::kInvalidArgument, path + ": not a readable PCD file (bad header, or data shorter than declared)");
  } else if (ext == ".xyz" || ext == ".csv" || ext == ".txt") {
    auto text = ReadTextCloud(path, options.columns);
    if (!text) return text;
    return Finish(path, std::move(*text), options, report);
  } else {
    return Fail(ErrorCode::kInvalidArgument,
                path + ": unknown point cloud format '" + ext + "' (use .ply, .pcd, .xyz, .csv or .txt)");
  }
  auto cloud = Convert(path, blob);
  if (!cloud) return cloud;
  return Finish(path, std::move(*cloud), options, report);
}


Result<void> WriteCsv(const std::string& path, const Cloud& cloud) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(errno) + ")");
    out << "x,y,z";
    if (cloud.has_normals()) out << ",nx,ny,nz";
    if (cloud.has_rgb()) out << ",r,g,b";
    for (const auto& [name, values] : cloud.scalars) out << "," << name;
    out << "\n";
    char line[64];
    for (size_t i = 0; i < cloud.size(); ++i) {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g", cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z());
      out << line;
      if (cloud.has_normals()) {
        std::snprintf(line, sizeof line, ",%.7g,%.7g,%.7g", cloud.normals[i].x(), cloud.normals[i].y(), cloud.normals[i].z());
        out << line;
      }
      if (cloud.has_rgb()) out << "," << int(cloud.rgb[i][0]) << "," << int(cloud.rgb[i][1]) << "," << int(cloud.rgb[i][2]);
      for (const auto& [name, values] : cloud.scalars) {
        std::snprintf(line, sizeof line, ",%.9g", values[i]);
        out << line;
      }
      out << "\n";
    }
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      return Fail(ErrorCode::kIo, path + ": write failed (" + std::strerror(errno) + "); nothing was replaced");
    }
  }
  return CommitTempFile(tmp, path);
}

Result<void> WriteCloud(const std::string& path, const Cloud& cloud) {
  const std::string ext = Extension(path);
  return ext == ".csv" || ext == ".xyz" || ext == ".txt" ? WriteCsv(path, cloud) : WritePly(path, cloud);
}

Result<void> WritePly(const std::string& path, const Cloud& cloud) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(errno) + ")");
    out << "ply\nformat binary_little_endian 1.0\ncomment written by phenorig\n";
    out << "element vertex " << cloud.size() << "\n";
    out << "property float x\nproperty float y\nproperty float z\n";
    if (cloud.has_normals()) out << "property float nx\nproperty float ny\nproperty float nz\n";
    if (cloud.has_rgb()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    for (const auto& [name, values] : cloud.scalars) out << "property float " << name << "\n";
    out << "end_header\n";
    // Records are little-endian: this host is (x86-64 and the usual ARM boards). Packed a block
    // of records at a time into one reused buffer: a write per point costs more than the data,
    // and a buffer for the whole cloud costs its page faults (0.2 s for 48 MB here).
    const size_t stride = 12 + (cloud.has_normals() ? 12 : 0) + (cloud.has_rgb() ? 3 : 0) + 4 * cloud.scalars.size();
    const size_t block = std::max<size_t>(1, (1u << 20) / stride);
    std::vector<const std::vector<float>*> scalars;
    for (const auto& [name, values] : cloud.scalars) scalars.push_back(&values);
    std::vector<char> buffer(stride * block);
    for (size_t begin = 0; begin < cloud.size() && out; begin += block) {
      const size_t end = std::min(cloud.size(), begin + block);
      char* w = buffer.data();
      for (size_t i = begin; i < end; ++i) {
        std::memcpy(w, cloud.xyz[i].data(), 12), w += 12;
        if (cloud.has_normals()) std::memcpy(w, cloud.normals[i].data(), 12), w += 12;
        if (cloud.has_rgb()) std::memcpy(w, cloud.rgb[i].data(), 3), w += 3;
        for (const std::vector<float>* values : scalars) std::memcpy(w, &(*values)[i], 4), w += 4;
      }
      out.write(buffer.data(), static_cast<std::streamsize>(w - buffer.data()));
    }
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      return Fail(ErrorCode::kIo, path + ": write failed (" + std::strerror(errno) + "); nothing was replaced");
    }
  }
  return CommitTempFile(tmp, path);
}

}  // namespace phenorig::traits
