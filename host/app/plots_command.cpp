// `phenorig plots CLOUD --plots MAP`: every plot of a field cloud by its map, one row per plot
// with the map's attributes and the plot's canopy roughness, height, cover, LAI and inclination.
// The ground is found once for the whole field (the cloth's model: heights above the local
// ground), then each plot is clipped by its polygon and measured on its own; a plot that cannot
// be (an invalid polygon, no points inside) is named in one line and the others go on.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "field_commands.hpp"
#include "geo/plot_geojson.hpp"
#include "json_csv.hpp"
#include "geo/plot_map.hpp"
#include "traits/field/cloth_ground.hpp"
#include "traits/field/plant_instances.hpp"
#include "traits/field/plot_traits.hpp"
#include "traits/field/regularise.hpp"
#include "traits/filter/morton.hpp"
#include "traits/io/cloud_io.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

struct PlotsArgs {
  std::string cloud, map, crs, out, format = "csv", columns;
  traits::ClothOptions cloth;
  traits::PlotTraitOptions traits;
  bool regularise = false;
  bool count_plants = false;
  std::string species = "generic";  // the plant-instance settings of --count-plants
};

// plant_count: plants-in-plot's instances in the plot, on its inliers and on a ground found
// again for them (a finer cloth, and a threshold under the stems' lowest layer, which the plots'
// ground is not).
Result<size_t> CountPlants(const traits::Cloud& plot, const std::string& species) {
  auto found = traits::FindPlantInstances(plot, traits::InstanceGroundOptions(true), traits::InstanceOptionsFor(species));
  if (!found) return tl::unexpected(found.error());
  return found->instances.plants.size();
}

// The results' keys, after the map's attributes (a contract: scripts read them by name).
const std::vector<std::string> kResultKeys = {"canopy_roughness", "point_roughness_median_m", "point_roughness_iqr_m", "height_m",
                                              "cover", "lai", "inclination", "plant_count", "points", "rows", "area_m2", "note"};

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

// Each point's plot (its index in the map; -1 in none), in one pass over the cloud: a point in
// two plots' polygons goes to the earlier. Each polygon's bounding box is entered in the cells of
// a coarse grid it covers, so a point is tested only against the polygons near it.
std::vector<int> PlotOfEachPoint(const traits::Cloud& cloud, const geo::PlotMap& map) {
  struct Candidate {
    int plot;
    const geo::Polygon* polygon;
  };
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const geo::Plot& plot : map.plots)
    for (const geo::Polygon& polygon : plot.polygons)
      for (const auto& p : polygon.outer) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<int> plot_of(cloud.size(), -1);
  if (!(hi.x() >= lo.x())) return plot_of;  // no usable polygon
  constexpr int kCells = 256;  // per side; a plot of a 100-plot map spans a few
  const Eigen::Vector2d cell = ((hi - lo) / kCells).cwiseMax(Eigen::Vector2d::Constant(1e-6));
  auto cell_of = [&](double v, int axis) { return std::clamp(static_cast<int>(std::floor((v - lo[axis]) / cell[axis])), 0, kCells - 1); };
  std::vector<std::vector<Candidate>> grid(kCells * kCells);
  for (size_t k = 0; k < map.plots.size(); ++k)
    for (const geo::Polygon& polygon : map.plots[k].polygons) {
      Eigen::Vector2d a = polygon.outer.front(), b = a;
      for (const auto& p : polygon.outer) a = a.cwiseMin(p), b = b.cwiseMax(p);
      for (int cx = cell_of(a.x(), 0); cx <= cell_of(b.x(), 0); ++cx)
        for (int cy = cell_of(a.y(), 1); cy <= cell_of(b.y(), 1); ++cy) grid[cy * kCells + cx].push_back({static_cast<int>(k), &polygon});
    }
  for (uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d w = cloud.World(i);
    if (w.x() < lo.x() || w.x() > hi.x() || w.y() < lo.y() || w.y() > hi.y()) continue;
    for (const Candidate& c : grid[cell_of(w.y(), 1) * kCells + cell_of(w.x(), 0)])  // in map order
      if (geo::Contains(*c.polygon, w.x(), w.y())) {
        plot_of[i] = c.plot;
        break;
      }
  }
  return plot_of;
}

nlohmann::ordered_json Unmeasured(const std::string& why) {
  nlohmann::ordered_json r;
  for (const auto& key : kResultKeys) r[key] = nullptr;
  r["note"] = why;
  return r;
}

int Run(const PlotsArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig plots: " << m << "\n";
    return 1;
  };
  if (auto ok = a.cloth.Check(); !ok) return fail(ok.error().message);
  auto cloud = ReadFieldCloud(a.cloud, a.columns);
  if (!cloud) return fail(cloud.error().message);
  auto map = geo::ReadPlotMap(a.map, {cloud->crs, a.crs});
  if (!map) return fail(map.error().message);
  if (!map->reprojected_from.empty())
    std::cerr << a.map << ": reprojected from " << map->reprojected_from << " to the cloud's " << geo::CrsName(map->crs) << "\n";
  if (cloud->crs.empty() && a.crs.empty()) std::cerr << "phenorig plots: neither the cloud nor " << a.map << " names a CRS: taken as the same\n";
  if (a.regularise) {
    traits::RegulariseReport report;
    auto regular = traits::Regularise(*cloud, {}, &report);
    if (!regular) return fail(a.cloud + ": --regularise: " + regular.error().message);
    std::fprintf(stderr, "regularised: %zu surface points, %.1f m^2 of mesh (%zu triangles repair holes), %zu sampled, %zu kept\n",
                 report.surface_points, report.mesh_area_m2, report.repair_triangles, report.sampled, report.kept);
    *cloud = std::move(*regular);
  }
  // Morton order: the neighbour searches of roughness and the cloth run faster on a coherent cloud.
  traits::SortMorton(*cloud);
  const auto t0 = std::chrono::steady_clock::now();
  auto ground = traits::ClothGround(*cloud, a.cloth);
  if (!ground) return fail(a.cloud + ": " + ground.error().message);
  std::fprintf(stderr, "ground: %zu of %zu points, %.2f s\n", ground->ground_points, cloud->size(), Since(t0));

  const std::vector<int> plot_of = PlotOfEachPoint(*cloud, *map);
  std::vector<std::vector<uint32_t>> points_of(map->plots.size());
  for (uint32_t i = 0; i < cloud->size(); ++i)
    if (plot_of[i] >= 0) points_of[static_cast<size_t>(plot_of[i])].push_back(i);
  std::vector<int> row_of(cloud->size(), -1);
  std::vector<float> roughness_of(cloud->size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<nlohmann::ordered_json> results;
  size_t measured = 0;
  for (size_t k = 0; k < map->plots.size(); ++k) {
    const geo::Plot& plot = map->plots[k];
    const std::string name = a.map + ": feature " + std::to_string(plot.feature) + " (plot " + plot.id + ")";
    if (!plot.problem.empty()) {
      std::cerr << name << ": " << plot.problem << "\n";
      results.push_back(Unmeasured(plot.problem));
      continue;
    }
    const std::vector<uint32_t>& inside = points_of[k];
    if (inside.empty()) {
      const std::string why = "no point of the cloud inside its polygon (does it lie outside the cloud?)";
      std::cerr << name << ": " << why << "\n";
      results.push_back(Unmeasured(why));
      continue;
    }
    traits::Cloud part;
    part.origin = cloud->origin;
    part.crs = cloud->crs;
    std::vector<float>& hag = part.scalars["height_above_ground_m"];
    for (uint32_t i : inside) part.xyz.push_back(cloud->xyz[i]), hag.push_back(ground->height_above_ground_m[i]);
    if (a.count_plants && cloud->has_rgb())
      for (uint32_t i : inside) part.rgb.push_back(cloud->rgb[i]);
    auto t = traits::MeasurePlot(part, plot.area_m2, a.traits);
    if (!t) {
      std::cerr << name << ": " << t.error().message << "\n";
      results.push_back(Unmeasured(t.error().message));
      continue;
    }
    for (size_t n = 0; n < inside.size(); ++n) row_of[inside[n]] = t->row[n], roughness_of[inside[n]] = t->point_roughness[n];
    nlohmann::ordered_json r;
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
    std::fprintf(stderr, "plot %s (%zu of %zu): %zu points, %d rows (%d kept), CR %s\n", plot.id.c_str(), k + 1, map->plots.size(),
                 t->points, t->rows_found, t->rows_kept, t->roughness ? std::to_string(t->roughness->canopy_roughness).c_str() : "none");
    results.push_back(std::move(r));
    ++measured;
  }
  const std::string table = a.format == "geojson" ? geo::PlotsGeoJson(*map, results) : PlotsCsv(*map, results);
  if (a.out.empty()) {
    std::cout << table;
  } else {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (ec) return fail(a.out + ": cannot create the folder (" + ec.message() + ")");
    const std::string file = a.out + (a.format == "geojson" ? "/plots.geojson" : "/plots.csv");
    if (auto ok = WriteFileAtomically(file, table); !ok) return fail(ok.error().message);
    // The labelled cloud: each point's plot (its index in the map, -1 outside every plot), row,
    // ground flag, height above the ground and roughness.
    auto as_float = [](const std::vector<int>& v) { return std::vector<float>(v.begin(), v.end()); };
    cloud->scalars["plot"] = as_float(plot_of);
    cloud->scalars["row"] = as_float(row_of);
    cloud->scalars["ground"] = std::vector<float>(ground->ground.begin(), ground->ground.end());
    cloud->scalars["height_above_ground_m"] = ground->height_above_ground_m;
    cloud->scalars["point_roughness"] = std::move(roughness_of);
    if (auto ok = traits::WriteCloud(a.out + "/plots.ply", *cloud, {{"plot", "row", "ground"}, {}}); !ok) return fail(ok.error().message);
    std::cerr << "wrote " << file << " and " << a.out << "/plots.ply\n";
  }
  if (measured == 0) return fail("no plot of " + a.map + " could be measured");
  return 0;
}

}  // namespace

void AddPlotsCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<PlotsArgs>();
  // Crops, not airborne terrain: a cloth of about the soil points' spacing, and a threshold that
  // keeps low leaves off the ground.
  a->cloth.resolution_m = 0.2;
  a->cloth.class_threshold_m = 0.05;
  CLI::App* c = app.add_subcommand(
      "plots",
      "Every plot of a field cloud by its plot map: one row per plot with the map's attributes, then canopy_roughness, "
      "point_roughness_median_m, point_roughness_iqr_m (Herrero-Huerta et al. 2020: rows by connected components, point "
      "roughness in each row), height_m (top 10 % above the local ground), cover, lai, inclination (Shreeshan et al. 2020's "
      "voxels), plant_count (with --count-plants: plants-in-plot's instances), points, rows, area_m2, note");
  c->add_option("cloud", a->cloud, "The field cloud, in a projected CRS in metres (.las, .ply, .pcd, .xyz, .csv)")->required();
  c->add_option("--plots", a->map, "The plot map: GeoJSON, Shapefile, GeoPackage (polygons with attributes)")->required();
  c->add_option("--crs", a->crs, "The CRS of whichever of the cloud and the map names none, e.g. EPSG:32614");
  c->add_option("--out", a->out, "Write plots.csv (or plots.geojson) and plots.ply (plot, row, ground, height_above_ground_m, point_roughness) here");
  c->add_option("--format", a->format, "csv or geojson (each polygon with its results)")->check(CLI::IsMember({"csv", "geojson"}))->capture_default_str();
  c->add_option("--columns", a->columns, "Column spec of a text cloud, e.g. x,y,z,r,g,b");
  c->add_flag("--drop-border-rows", a->traits.drop_border_rows, "Leave each plot's first and last rows out of its roughness (the paper's border effect)");
  c->add_option("--row-grid", a->traits.row_grid_m, "Rows: the connected components' grid step, metres")->capture_default_str();
  c->add_option("--row-min-points", a->traits.row_min_points, "Rows: smaller components are dropped")->capture_default_str();
  c->add_option("--radius", a->traits.roughness_radius_m, "Point roughness: the sphere's radius, metres")->capture_default_str();
  c->add_option("--vegetation-height", a->traits.vegetation_height_m, "A point this far above the ground (m) is vegetation")->capture_default_str();
  c->add_option("--voxel", a->traits.voxel_m, "Cover, LAI and inclination: the cell and voxel edge, metres (about the point spacing)")->capture_default_str();
  c->add_option("--ground-resolution", a->cloth.resolution_m, "The ground's cloth grid step, metres")->capture_default_str();
  c->add_option("--class-threshold", a->cloth.class_threshold_m, "A point this close to the cloth (m) is ground")->capture_default_str();
  c->add_flag("--hue", a->cloth.hue, "HCSF: points of vegetation's hue neither stop the cloth nor are ground (needs colours)");
  c->add_flag("--count-plants", a->count_plants,
              "Fill plant_count with the plants found in each plot as `phenorig plants-in-plot` finds them (stems in a layer "
              "1-2.5 cm above a finer ground of each plot's own)");
  c->add_option("--species", a->species, "The crop, for --count-plants (wheat, maize and sorghum leaves reach further)")
      ->capture_default_str();
  c->add_flag("--regularise", a->regularise,
              "First regularise the field's point density as `phenorig regularise` does with its defaults (a photogrammetric "
              "cloud's holes and dense patches otherwise weigh on the roughness)");
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace phenorig::app
