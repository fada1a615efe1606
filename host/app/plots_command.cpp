// `phenorig plots CLOUD --plots MAP`: every plot of a field cloud by its map, one row per plot
// with the map's attributes and the plot's canopy roughness, height, cover, LAI and inclination.
// The ground is found once for the whole field (the cloth's model: heights above the local
// ground), then each plot is clipped by its polygon and measured on its own; a plot that cannot
// be (an invalid polygon, no points inside) is named in one line and the others go on. A LAS
// larger than memory is read plot by plot instead (plots_by_plot.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include "field_commands.hpp"
#include "geo/plot_map.hpp"
#include "plot_measure.hpp"
#include "plots_by_plot.hpp"
#include "traits/field/cloth_ground.hpp"
#include "traits/field/plot_traits.hpp"
#include "traits/field/regularise.hpp"
#include "traits/filter/morton.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/io/las.hpp"
#include "traits/io/mapped_file.hpp"

namespace phenorig::app {

namespace {

int Run(const PlotsArgs& a) {
  const auto fail = PlotsFailed;
  if (auto ok = a.cloth.Check(); !ok) return fail(ok.error().message);
  std::string ext = std::filesystem::path(a.cloud).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".las") {
    auto file = traits::MappedFile::Open(a.cloud);
    if (!file) return fail(file.error().message);
    auto las = traits::OpenLas(a.cloud, file->text());
    if (!las) return fail(las.error().message);
    if (a.plot_by_plot || static_cast<double>(las->info.points) > a.max_points_whole) {
      if (!a.plot_by_plot)
        std::cerr << a.cloud << ": " << las->info.points << " points, more than --max-points-whole: read plot by plot\n";
      return RunPlotByPlot(a, *las);
    }
  } else if (a.plot_by_plot) {
    return fail(a.cloud + ": --plot-by-plot reads LAS files (this is " + (ext.empty() ? "no LAS" : ext) + ")");
  }
  auto cloud = ReadFieldCloud(a.cloud, a.columns);
  if (!cloud) return fail(cloud.error().message);
  auto map = ReadPlotsMap(a, cloud->crs);
  if (!map) return fail(map.error().message);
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

  const PlotLocator locator(*map, 0);
  std::vector<int> plot_of(cloud->size());
  for (uint32_t i = 0; i < cloud->size(); ++i) {
    const Eigen::Vector3d w = cloud->World(i);
    plot_of[i] = locator.PlotOf(w.x(), w.y());
  }
  std::vector<std::vector<uint32_t>> points_of(map->plots.size());
  for (uint32_t i = 0; i < cloud->size(); ++i)
    if (plot_of[i] >= 0) points_of[static_cast<size_t>(plot_of[i])].push_back(i);
  std::vector<int> row_of(cloud->size(), -1);
  std::vector<float> roughness_of(cloud->size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<nlohmann::ordered_json> results;
  size_t measured = 0;
  for (size_t k = 0; k < map->plots.size(); ++k) {
    const geo::Plot& plot = map->plots[k];
    const std::string name = PlotName(a, plot);
    const std::vector<uint32_t>& inside = points_of[k];
    if (const std::string why = WhyUnmeasurable(plot, inside.size()); !why.empty()) {
      std::cerr << name << ": " << why << "\n";
      results.push_back(Unmeasured(why));
      continue;
    }
    const traits::Cloud part = PlotPart(*cloud, inside, ground->height_above_ground_m, a.count_plants);
    PlotOutcome outcome = MeasureOnePlot(part, plot, name, k, map->plots.size(), a);
    if (outcome.measured) {
      for (size_t n = 0; n < inside.size(); ++n) row_of[inside[n]] = outcome.row[n], roughness_of[inside[n]] = outcome.roughness[n];
      ++measured;
    }
    results.push_back(std::move(outcome.result));
  }
  std::string file;
  if (!WritePlotsTable(a, *map, results, &file)) return 1;
  if (!a.out.empty()) {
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
  c->add_flag("--plot-by-plot", a->plot_by_plot,
              "Read a LAS a plot at a time (for a field larger than memory): each plot's ground is found on it and a margin "
              "around it, and plots.ply holds the points inside the plots");
  c->add_option("--max-points-whole", a->max_points_whole, "A LAS with more points than this is read plot by plot")->capture_default_str();
  c->add_flag("--regularise", a->regularise,
              "First regularise the field's point density as `phenorig regularise` does with its defaults (a photogrammetric "
              "cloud's holes and dense patches otherwise weigh on the roughness)");
  c->callback([a, exit_code] { *exit_code = Run(*a); });
}

}  // namespace phenorig::app
