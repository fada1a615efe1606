#include "plot_measure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "geo/plot_geojson.hpp"
#include "json_csv.hpp"
#include "traits/field/plant_instances.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

const std::vector<std::string> kResultKeys = {"canopy_roughness", "point_roughness_median_m", "point_roughness_iqr_m", "height_m",
                                              "cover", "lai", "inclination", "plant_count", "points", "rows", "area_m2", "note"};

namespace {

// plant_count: plants-in-plot's instances in the plot, on its inliers and on a ground found
// again for them (a finer cloth, and a threshold under the stems' lowest layer, which the plots'
// ground is not).
Result<size_t> CountPlants(const traits::Cloud& plot, const std::string& species) {
  auto found = traits::FindPlantInstances(plot, traits::InstanceGroundOptions(true), traits::InstanceOptionsFor(species));
  if (!found) return tl::unexpected(found.error());
  return found->instances.plants.size();
}

std::string PlotsCsv(const geo::PlotMap& map, const std::vector<nlohmann::ordered_json>& results) {
  std::string out;
  for (const auto& name : map.attribute_names) out += CsvCell(name) + ",";
  for (size_t k = 0; k < kResultKeys.size(); ++k) out += kResultKeys[k] + (k + 1 < kResultKeys.size() ? "," : "\n");
  for (size_t i = 0; i < map.plots.size(); ++i) {
    for (const auto& [name, value] : map.plots[i].attributes) out += CsvCell(value) + ",";
    for (size_t k = 0; k < kResultKeys.size(); ++k)
      out += CsvValue(results[i].value(kResultKeys[k], nlohmann::ordered_json())) + (k + 1 < kResultKeys.size() ? "," : "\n");
  }
  return out;
}

}  // namespace

PlotLocator::PlotLocator(const geo::PlotMap& map, double margin_m) {
  low_ = Eigen::Vector2d::Constant(INFINITY), high_ = -low_;
  std::vector<Candidate> all;
  for (size_t k = 0; k < map.plots.size(); ++k)
    for (const geo::Polygon& polygon : map.plots[k].polygons) {
      if (polygon.outer.empty()) continue;
      Eigen::Vector2d a = polygon.outer.front(), b = a;
      for (const auto& p : polygon.outer) a = a.cwiseMin(p), b = b.cwiseMax(p);
      a.array() -= margin_m, b.array() += margin_m;
      all.push_back({static_cast<int>(k), &polygon, a, b});
      low_ = low_.cwiseMin(a), high_ = high_.cwiseMax(b);
    }
  if (all.empty()) return;  // no usable polygon
  cell_ = ((high_ - low_) / kCells).cwiseMax(Eigen::Vector2d::Constant(1e-6));
  grid_.resize(kCells * kCells);
  for (const Candidate& c : all)  // in map order
    for (int cx = CellOf(c.low.x(), 0); cx <= CellOf(c.high.x(), 0); ++cx)
      for (int cy = CellOf(c.low.y(), 1); cy <= CellOf(c.high.y(), 1); ++cy) grid_[cy * kCells + cx].push_back(c);
}

int PlotLocator::CellOf(double v, int axis) const {
  return std::clamp(static_cast<int>(std::floor((v - low_[axis]) / cell_[axis])), 0, kCells - 1);
}

const std::vector<PlotLocator::Candidate>& PlotLocator::CellAt(double x, double y) const {
  if (grid_.empty() || x < low_.x() || x > high_.x() || y < low_.y() || y > high_.y()) return none_;
  return grid_[CellOf(y, 1) * kCells + CellOf(x, 0)];
}

int PlotLocator::PlotOf(double x, double y) const {
  for (const Candidate& c : CellAt(x, y))
    if (geo::Contains(*c.polygon, x, y)) return c.plot;
  return -1;
}

void PlotLocator::Near(double x, double y, std::vector<int>& plots) const {
  plots.clear();
  for (const Candidate& c : CellAt(x, y))
    if (x >= c.low.x() && x <= c.high.x() && y >= c.low.y() && y <= c.high.y() && (plots.empty() || plots.back() != c.plot))
      plots.push_back(c.plot);
}

Result<geo::PlotMap> ReadPlotsMap(const PlotsArgs& a, const std::string& cloud_crs) {
  auto map = geo::ReadPlotMap(a.map, {cloud_crs, a.crs});
  if (!map) return map;
  if (!map->reprojected_from.empty())
    std::cerr << a.map << ": reprojected from " << map->reprojected_from << " to the cloud's " << geo::CrsName(map->crs) << "\n";
  if (cloud_crs.empty() && a.crs.empty()) std::cerr << "phenorig plots: neither the cloud nor " << a.map << " names a CRS: taken as the same\n";
  return map;
}

std::string WhyUnmeasurable(const geo::Plot& plot, size_t points_inside) {
  if (!plot.problem.empty()) return plot.problem;
  if (points_inside == 0) return "no point of the cloud inside its polygon (does it lie outside the cloud?)";
  return "";
}

std::string PlotName(const PlotsArgs& a, const geo::Plot& plot) {
  return a.map + ": feature " + std::to_string(plot.feature) + " (plot " + plot.id + ")";
}

int PlotsFailed(const std::string& message) {
  std::cerr << "phenorig plots: " << message << "\n";
  return 1;
}

traits::Cloud PlotPart(const traits::Cloud& from, const std::vector<uint32_t>& inside, const std::vector<float>& height, bool colours) {
  traits::Cloud part;
  part.origin = from.origin;
  part.crs = from.crs;
  std::vector<float>& hag = part.scalars["height_above_ground_m"];
  for (uint32_t i : inside) part.xyz.push_back(from.xyz[i]), hag.push_back(height[i]);
  if (colours && from.has_rgb())
    for (uint32_t i : inside) part.rgb.push_back(from.rgb[i]);
  return part;
}

nlohmann::ordered_json Unmeasured(const std::string& why) {
  nlohmann::ordered_json r;
  for (const auto& key : kResultKeys) r[key] = nullptr;
  r["note"] = why;
  return r;
}

PlotOutcome MeasureOnePlot(const traits::Cloud& part, const geo::Plot& plot, const std::string& name, size_t k, size_t plots,
                           const PlotsArgs& a) {
  PlotOutcome outcome;
  auto t = traits::MeasurePlot(part, plot.area_m2, a.traits);
  if (!t) {
    std::cerr << name << ": " << t.error().message << "\n";
    outcome.result = Unmeasured(t.error().message);
    return outcome;
  }
  outcome.row = t->row;
  outcome.roughness = t->point_roughness;
  nlohmann::ordered_json& r = outcome.result;
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  r["canopy_roughness"] = t->roughness ? number(t->roughness->canopy_roughness) : nullptr;
  r["point_roughness_median_m"] = t->roughness ? number(t->roughness->median_m) : nullptr;
  r["point_roughness_iqr_m"] = t->roughness ? number(t->roughness->iqr_m) : nullptr;
  r["height_m"] = t->vegetation_points ? number(t->height_m) : nullptr;
  r["cover"] = number(t->cover);
  r["lai"] = number(t->lai);
  r["inclination"] = number(t->inclination);
  r["plant_count"] = nullptr;
  if (a.count_plants) {
    auto count = CountPlants(part, a.species);
    if (count) r["plant_count"] = *count;
    else std::cerr << name << ": plant_count: " << count.error().message << "\n";
  }
  r["points"] = t->points;
  r["rows"] = t->rows_kept;
  r["area_m2"] = plot.area_m2;
  r["note"] = t->note;
  if (!t->note.empty()) std::cerr << name << ": " << t->note << "\n";
  std::fprintf(stderr, "plot %s (%zu of %zu): %zu points, %d rows (%d kept), CR %s\n", plot.id.c_str(), k + 1, plots, t->points,
               t->rows_found, t->rows_kept, t->roughness ? std::to_string(t->roughness->canopy_roughness).c_str() : "none");
  outcome.measured = true;
  return outcome;
}

bool WritePlotsTable(const PlotsArgs& a, const geo::PlotMap& map, const std::vector<nlohmann::ordered_json>& results,
                     std::string* written) {
  const std::string table = a.format == "geojson" ? geo::PlotsGeoJson(map, results) : PlotsCsv(map, results);
  if (a.out.empty()) {
    std::cout << table;
    return true;
  }
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) {
    PlotsFailed(a.out + ": cannot create the folder (" + ec.message() + ")");
    return false;
  }
  *written = a.out + (a.format == "geojson" ? "/plots.geojson" : "/plots.csv");
  if (auto ok = WriteFileAtomically(*written, table); !ok) {
    PlotsFailed(ok.error().message);
    return false;
  }
  return true;
}

}  // namespace phenorig::app
