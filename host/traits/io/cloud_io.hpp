// Reading and writing point clouds.
//
// PLY (ASCII, binary little and big endian, float or double, lists, any extra properties,
// PlantEye's x y z intensity xpos profile) and PCD (ascii, binary, binary_compressed) are read by
// our own readers (ply_reader, pcd_reader), which check every count against the file before
// they allocate and read a file exactly as its header says or refuse it in one line. Writing is our own binary little-endian PLY with standard property
// names (CloudCompare and Open3D open it), written atomically. Text clouds (.xyz, .csv, .txt)
// are read by text_cloud.hpp, LAS by las.hpp (LAZ is refused, saying how to decompress it).
#pragma once
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "traits/cloud.hpp"
#include "traits/io/ply_reader.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct ReadOptions {
  bool drop_non_finite = true;  // NaN, infinite or impossibly far coordinates: drop and count (else refuse)
  std::string columns;          // XYZ/CSV text: column spec, e.g. "x,y,z,r,g,b" (see text_cloud.hpp)
};

// No scene on Earth has a point farther than this from its origin (half the planet's
// circumference; UTM and ECEF coordinates are well inside it).
inline constexpr double kMaxCoordinateM = 2e7;

struct ReadReport {
  size_t points_read = 0;
  size_t non_finite_dropped = 0;
  size_t far_dropped = 0;  // beyond kMaxCoordinateM
};

// "dropped N points with NaN or infinite coordinates, M farther than ... km from the origin",
// or empty when nothing was dropped: the one line a command prints about it.
std::string DroppedSummary(const ReadReport& report);

Result<Cloud> ReadCloud(const std::string& path, const ReadOptions& options = {}, ReadReport* report = nullptr);
// The same for a file's bytes already in memory; the format is taken from `name`'s extension.
Result<Cloud> ParseCloud(const std::string& name, std::string_view bytes, const ReadOptions& options = {},
                         ReadReport* report = nullptr);
// A PLY mesh: its vertices (every one kept, so the faces' indices hold; a non-finite vertex is
// refused) and its faces, none for a PLY that has only vertices.
struct PlyMesh {
  Cloud vertices;
  PlyFaces faces;
};
Result<PlyMesh> ReadPlyMesh(const std::string& path);

// What else a PLY carries: scalars written as 32-bit integers (labels), and header comments.
struct PlyExtras {
  std::set<std::string> integer_fields;
  std::vector<std::string> comments;
};
// Binary little-endian PLY: x y z (float; double, in world coordinates, for a cloud with an
// origin), nx ny nz, red green blue, then each scalar as float
// (or int, for the extras' integer fields).
Result<void> WritePly(const std::string& path, const Cloud& cloud, const PlyExtras& extras = {});
// The same bytes into a stream (a reply); the caller checks the stream.
void WritePly(std::ostream& out, const Cloud& cloud, const PlyExtras& extras = {});
// The same in two parts, for a file written a part at a time: the header for `points` points
// shaped like `cloud` (origin, normals, colours, scalars), then each part's records (every part
// shaped alike).
void WritePlyHeader(std::ostream& out, const Cloud& cloud, const PlyExtras& extras, size_t points);
void WritePlyRecords(std::ostream& out, const Cloud& cloud, const PlyExtras& extras = {});
// CSV with a header line: x,y,z[,nx,ny,nz][,r,g,b][,scalar...] (world coordinates to 0.1 mm for
// a cloud with an origin); readable back by ReadCloud.
Result<void> WriteCsv(const std::string& path, const Cloud& cloud);
// By extension: .las as LAS 1.2 (las.hpp), .csv, .xyz or .txt as CSV, anything else as binary PLY.
// `extras` apply where the file is PLY.
Result<void> WriteCloud(const std::string& path, const Cloud& cloud, const PlyExtras& extras = {});

}  // namespace phenorig::traits
