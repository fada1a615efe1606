// What every parser owes any input, however hostile: a result, or a refusal of one printable
// line that names the file. One definition for the fuzz targets (which trap when it breaks) and
// for the unit test that replays the corpus and every input that ever crashed.
#pragma once
#include <cmath>
#include <string_view>

#include "analysis/data_table.hpp"
#include "rig/rig_file.hpp"
#include "store/plant_fields.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::fuzzing {

inline bool OnePrintableLine(std::string_view m) {
  for (const char ch : m)
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) return false;
  return !m.empty();
}

// A PLY read as a mesh: the same vertices, and faces whose every index names one of them and
// whose scalars are one per triangle.
inline bool PlyFacesContractHolds(const std::string& name, std::string_view bytes) {
  traits::PlyFaces faces;
  auto vertices = traits::ParsePly(name, bytes, &faces);
  if (!vertices) return OnePrintableLine(vertices.error().message) && vertices.error().message.rfind(name, 0) == 0;
  for (const auto& t : faces.triangles)
    for (uint32_t v : t)
      if (v >= vertices->size()) return false;
  for (const auto& [field, values] : faces.scalars)
    if (values.size() != faces.triangles.size()) return false;
  return true;
}

// A cloud reader: `ext` is ".ply", ".pcd" or ".xyz".
inline bool CloudContractHolds(std::string_view ext, std::string_view bytes) {
  using namespace traits;
  const std::string name = "fuzz" + std::string(ext);
  auto cloud = ParseCloud(name, bytes);
  if (!cloud) return OnePrintableLine(cloud.error().message) && cloud.error().message.rfind(name, 0) == 0;
  if (cloud->empty()) return false;
  if (!(cloud->rgb.empty() || cloud->rgb.size() == cloud->size())) return false;
  if (!(cloud->normals.empty() || cloud->normals.size() == cloud->size())) return false;
  for (const auto& [field, values] : cloud->scalars)
    if (values.size() != cloud->size()) return false;
  for (size_t i = 0; i < cloud->size(); ++i)
    if (!cloud->xyz[i].allFinite() || cloud->World(i).cwiseAbs().maxCoeff() > kMaxCoordinateM) return false;
  if (ext == ".ply") return PlyFacesContractHolds(name, bytes);
  return true;
}

inline bool RigFileContractHolds(std::string_view text) {
  try {
    return !rig::ParseRigFile("fuzz.toml", text).name.empty();
  } catch (const ConfigError& e) {
    const std::string_view m = e.what();
    // toml++ quotes the offending text; newlines and NULs never reach the message.
    return m.rfind("fuzz.toml", 0) == 0 && m.find('\n') == std::string_view::npos && m.find('\0') == std::string_view::npos;
  }
}

inline bool PlantsCsvContractHolds(std::string_view text) {
  auto plants = store::ParsePlantsCsv("upload", text);
  if (!plants) return OnePrintableLine(plants.error().message) && plants.error().message.rfind("upload", 0) == 0;
  for (const store::Plant& p : *plants)
    if (!store::CheckPlant(p)) return false;
  return true;
}

// A traits table for `phenorig model`, as read and as widened from the long export: every column
// has one cell per row and numeric values where it says it is numeric.
inline bool TraitsTableContractHolds(std::string_view text) {
  auto table = analysis::ParseDataTable("traits.csv", text);
  if (!table) return OnePrintableLine(table.error().message) && table.error().message.rfind("traits.csv", 0) == 0;
  auto wide = analysis::WidenTraits(*table);
  if (!wide) return OnePrintableLine(wide.error().message) && wide.error().message.rfind("traits.csv", 0) == 0;
  for (const analysis::DataTable* t : {&*table, &*wide}) {
    if (t->cells.size() != t->columns.size() || t->values.size() != t->columns.size()) return false;
    for (size_t c = 0; c < t->columns.size(); ++c) {
      if (t->cells[c].size() != t->rows() || t->values[c].size() != t->rows()) return false;
      bool any = false;
      for (double v : t->values[c]) any = any || !std::isnan(v);
      if (t->numeric[c] != any) return false;
    }
  }
  return true;
}

}  // namespace phenorig::fuzzing
