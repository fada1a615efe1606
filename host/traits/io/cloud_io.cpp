#include "cloud_io.hpp"
#include "las.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mapped_file.hpp"
#include "pcd_reader.hpp"
#include "ply_reader.hpp"
#include "text_cloud.hpp"
#include "util/atomic_file.hpp"
#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

std::string Extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// "N points have NaN or infinite coordinates and M lie farther than 20000 km from the origin",
// naming only the kinds there are ("with", "farther" for a report of what was dropped).
std::string Counted(size_t bad, size_t far, const char* have, const char* lie) {
  std::string out;
  if (bad > 0) out = std::to_string(bad) + " points " + have + " NaN or infinite coordinates";
  if (far > 0)
    out += (out.empty() ? "" : " and ") + std::to_string(far) + " points " + lie + " farther than " +
           std::to_string(static_cast<long long>(kMaxCoordinateM / 1000)) + " km from the origin";
  return out;
}

// What every reader does last: non-finite coordinates, and coordinates farther from the origin
// than any scene on Earth (a flipped exponent byte), dropped with a count or refused; emptiness
// refused. (Each trait still bounds the grids it makes by the extent it is given.)
Result<Cloud> Finish(const std::string& path, Cloud cloud, const ReadOptions& opts, ReadReport* report) {
  const size_t n = cloud.size();
  std::vector<bool> keep(n, true);
  size_t bad = 0, far = 0, first_bad = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool finite = cloud.xyz[i].allFinite();
    if (finite && cloud.World(i).cwiseAbs().maxCoeff() <= kMaxCoordinateM) continue;
    if (bad + far == 0) first_bad = i;
    (finite ? far : bad) += 1;
    keep[i] = false;
  }
  if (bad + far > 0 && !opts.drop_non_finite)
    return Fail(ErrorCode::kInvalidArgument, path + ": " + Counted(bad, far, "have", "lie") + " (the first is point " +
                                                 std::to_string(first_bad) + "); allow dropping them to go on");
  if (bad + far > 0) cloud.Filter(keep);
  if (cloud.empty())
    return Fail(ErrorCode::kInvalidArgument,
                path + ": the cloud has no points" +
                    (bad + far > 0 ? " (all " + std::to_string(n) + " had NaN, infinite or impossibly far coordinates)" : ""));
  if (report != nullptr) *report = {n, bad, far};
  return cloud;
}

}  // namespace

std::string DroppedSummary(const ReadReport& r) {
  const std::string what = Counted(r.non_finite_dropped, r.far_dropped, "with", "lying");
  return what.empty() ? what : "dropped " + what;
}

Result<Cloud> ParseCloud(const std::string& name, std::string_view bytes, const ReadOptions& options, ReadReport* report) {
  const std::string ext = Extension(name);
  Result<Cloud> cloud = Fail(ErrorCode::kInvalidArgument, "");
  if (ext == ".ply") cloud = ParsePly(name, bytes);
  else if (ext == ".pcd") cloud = ParsePcd(name, bytes);
  else if (ext == ".las" || ext == ".laz") cloud = ParseLas(name, bytes);
  else if (ext == ".xyz" || ext == ".csv" || ext == ".txt") cloud = ParseTextCloud(name, bytes, options.columns);
  else
    return Fail(ErrorCode::kInvalidArgument,
                name + ": unknown point cloud format '" + Printable(ext) + "' (use .ply, .pcd, .las, .xyz, .csv or .txt)");
  if (!cloud) return cloud;
  return Finish(name, std::move(*cloud), options, report);
}

Result<Cloud> ReadCloud(const std::string& path, const ReadOptions& options, ReadReport* report) {
  if (!std::filesystem::exists(path)) return Fail(ErrorCode::kIo, path + ": no such file");
  auto file = MappedFile::Open(path);
  if (!file) return tl::unexpected(file.error());
  return ParseCloud(path, file->text(), options, report);
}

Result<PlyMesh> ReadPlyMesh(const std::string& path) {
  if (!std::filesystem::exists(path)) return Fail(ErrorCode::kIo, path + ": no such file");
  auto file = MappedFile::Open(path);
  if (!file) return tl::unexpected(file.error());
  PlyMesh mesh;
  auto vertices = ParsePly(path, file->text(), &mesh.faces);
  if (!vertices) return tl::unexpected(vertices.error());
  auto finished = Finish(path, std::move(*vertices), ReadOptions{.drop_non_finite = false, .columns = {}}, nullptr);
  if (!finished) return tl::unexpected(finished.error());
  mesh.vertices = std::move(*finished);
  return mesh;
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
    char line[96];
    const bool field = cloud.has_origin();
    for (size_t i = 0; i < cloud.size(); ++i) {
      if (field) {
        const Eigen::Vector3d p = cloud.World(i);  // to 0.1 mm, whatever the magnitude
        std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f", p.x(), p.y(), p.z());
      } else {
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g", cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z());
      }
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

Result<void> WriteCloud(const std::string& path, const Cloud& cloud, const PlyExtras& extras) {
  const std::string ext = Extension(path);
  if (ext == ".las") return WriteLas(path, cloud);
  return ext == ".csv" || ext == ".xyz" || ext == ".txt" ? WriteCsv(path, cloud) : WritePly(path, cloud, extras);
}

void WritePlyHeader(std::ostream& out, const Cloud& cloud, const PlyExtras& extras, size_t points) {
  out << "ply\nformat binary_little_endian 1.0\ncomment written by phenorig\n";
  for (const std::string& c : extras.comments) out << "comment " << c << "\n";
  if (!cloud.crs.empty()) {
    std::string crs = cloud.crs;  // one header line: a WKT's line breaks become spaces
    std::replace(crs.begin(), crs.end(), '\n', ' ');
    std::replace(crs.begin(), crs.end(), '\r', ' ');
    out << "comment crs " << crs << "\n";
  }
  out << "element vertex " << points << "\n";
  // Away from zero (a field's UTM), positions are written as doubles: float would round them.
  const char* position_type = cloud.has_origin() ? "double" : "float";
  for (const char* axis : {"x", "y", "z"}) out << "property " << position_type << " " << axis << "\n";
  if (cloud.has_normals()) out << "property float nx\nproperty float ny\nproperty float nz\n";
  if (cloud.has_rgb()) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& [name, values] : cloud.scalars)
    out << "property " << (extras.integer_fields.count(name) ? "int " : "float ") << name << "\n";
  out << "end_header\n";
}

void WritePlyRecords(std::ostream& out, const Cloud& cloud, const PlyExtras& extras) {
  const bool field = cloud.has_origin();
  // Records are little-endian: this host is (x86-64 and the usual ARM boards). Packed a block
  // of records at a time into one reused buffer: a write per point costs more than the data,
  // and a buffer for the whole cloud costs its page faults (0.2 s for 48 MB here).
  const size_t stride = (field ? 24 : 12) + (cloud.has_normals() ? 12 : 0) + (cloud.has_rgb() ? 3 : 0) + 4 * cloud.scalars.size();
  const size_t block = std::max<size_t>(1, (1u << 20) / stride);
  std::vector<const std::vector<float>*> scalars;
  std::vector<bool> integer;
  for (const auto& [name, values] : cloud.scalars) scalars.push_back(&values), integer.push_back(extras.integer_fields.count(name) > 0);
  std::vector<char> buffer(stride * block);
  for (size_t begin = 0; begin < cloud.size() && out; begin += block) {
    const size_t end = std::min(cloud.size(), begin + block);
    char* w = buffer.data();
    for (size_t i = begin; i < end; ++i) {
      if (field) {
        const Eigen::Vector3d p = cloud.World(i);
        std::memcpy(w, p.data(), 24), w += 24;
      } else {
        std::memcpy(w, cloud.xyz[i].data(), 12), w += 12;
      }
      if (cloud.has_normals()) std::memcpy(w, cloud.normals[i].data(), 12), w += 12;
      if (cloud.has_rgb()) std::memcpy(w, cloud.rgb[i].data(), 3), w += 3;
      for (size_t f = 0; f < scalars.size(); ++f) {
        const float v = (*scalars[f])[i];
        const int32_t whole = static_cast<int32_t>(std::lround(v));
        std::memcpy(w, integer[f] ? static_cast<const void*>(&whole) : static_cast<const void*>(&v), 4), w += 4;
      }
    }
    out.write(buffer.data(), static_cast<std::streamsize>(w - buffer.data()));
  }
}

void WritePly(std::ostream& out, const Cloud& cloud, const PlyExtras& extras) {
  WritePlyHeader(out, cloud, extras, cloud.size());
  WritePlyRecords(out, cloud, extras);
}

Result<void> WritePly(const std::string& path, const Cloud& cloud, const PlyExtras& extras) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Fail(ErrorCode::kIo, path + ": cannot write (" + std::strerror(errno) + ")");
    WritePly(out, cloud, extras);
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      return Fail(ErrorCode::kIo, path + ": write failed (" + std::strerror(errno) + "); nothing was replaced");
    }
  }
  return CommitTempFile(tmp, path);
}

}  // namespace phenorig::traits
