#include "plots_by_plot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "field_commands.hpp"
#include "traits/filter/morton.hpp"
#include "traits/io/cloud_io.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

// The labelled points of one plot, shaped as plots.ply's records: world positions (through the
// file's origin), colours where the file has them, and the labels.
traits::Cloud Labelled(const traits::Cloud& part, const std::vector<uint32_t>& inside, int plot, const PlotOutcome& outcome,
                       const traits::GroundResult& ground) {
  traits::Cloud out;
  out.origin = part.origin;
  out.crs = part.crs;
  std::vector<float>& plot_of = out.scalars["plot"];
  std::vector<float>& row = out.scalars["row"];
  std::vector<float>& is_ground = out.scalars["ground"];
  std::vector<float>& height = out.scalars["height_above_ground_m"];
  std::vector<float>& roughness = out.scalars["point_roughness"];
  for (size_t n = 0; n < inside.size(); ++n) {
    const uint32_t i = inside[n];
    out.xyz.push_back(part.xyz[i]);
    if (part.has_rgb()) out.rgb.push_back(part.rgb[i]);
    plot_of.push_back(static_cast<float>(plot));
    row.push_back(outcome.measured ? static_cast<float>(outcome.row[n]) : -1.0f);
    is_ground.push_back(ground.ground[i]);
    height.push_back(ground.height_above_ground_m[i]);
    roughness.push_back(outcome.measured ? outcome.roughness[n] : std::numeric_limits<float>::quiet_NaN());
  }
  return out;
}

}  // namespace

int RunPlotByPlot(const PlotsArgs& a, const traits::LasPoints& las) {
  const auto fail = PlotsFailed;
  if (a.regularise) return fail("--regularise works on the whole field: it cannot be combined with reading it plot by plot");
  auto map = ReadPlotsMap(a, las.crs);
  if (!map) return fail(map.error().message);
  const size_t plots = map->plots.size();
  // The ground of a plot is found on its points and those around it: a margin of 5 cloth cells
  // (at least a metre) keeps the cloth's edge, which sags, off the plot.
  const double margin = std::max(1.0, 5 * a.cloth.resolution_m);
  const PlotLocator locator(*map, margin);

  // One pass over the file: the points near each plot (indices, 8 bytes a point), and how many
  // lie inside each.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<uint64_t>> near(plots);
  std::vector<size_t> inside_count(plots, 0);
  std::vector<int> found;
  const uint64_t total = las.info.points;
  for (uint64_t i = 0; i < total; ++i) {
    const Eigen::Vector3d w = las.World(i);
    locator.Near(w.x(), w.y(), found);
    for (int k : found) near[static_cast<size_t>(k)].push_back(i);
    if (!found.empty())
      if (const int own = locator.PlotOf(w.x(), w.y()); own >= 0) ++inside_count[static_cast<size_t>(own)];
    if ((i + 1) % 10000000 == 0) std::fprintf(stderr, "placed %llu of %llu points\n", static_cast<unsigned long long>(i + 1),
                                              static_cast<unsigned long long>(total));
  }
  size_t inside_total = 0;
  for (size_t c : inside_count) inside_total += c;
  std::fprintf(stderr, "plot by plot: %llu points, %zu inside the %zu plots, placed in %.2f s\n", static_cast<unsigned long long>(total),
               inside_total, plots, Since(t0));

  // plots.ply is written a plot at a time into a temporary file, then put in place.
  std::ofstream ply;
  const std::string ply_path = a.out + "/plots.ply";
  const traits::PlyExtras extras{{"plot", "row", "ground"}, {"the points inside the plots, plot after plot (read plot by plot)"}};
  if (!a.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.out, ec);
    if (ec) return fail(a.out + ": cannot create the folder (" + ec.message() + ")");
    ply.open(ply_path + ".tmp", std::ios::binary | std::ios::trunc);
    if (!ply) return fail(ply_path + ": cannot write");
    traits::Cloud shape;
    shape.origin = las.origin, shape.crs = las.crs;
    if (las.has_rgb()) shape.rgb.resize(1);
    for (const char* field : {"plot", "row", "ground", "height_above_ground_m", "point_roughness"}) shape.scalars[field];
    traits::WritePlyHeader(ply, shape, extras, inside_total);
  }

  std::vector<nlohmann::ordered_json> results;
  size_t measured = 0;
  for (size_t k = 0; k < plots; ++k) {
    const geo::Plot& plot = map->plots[k];
    const std::string name = PlotName(a, plot);
    if (const std::string why = WhyUnmeasurable(plot, inside_count[k]); !why.empty()) {
      std::cerr << name << ": " << why << "\n";
      results.push_back(Unmeasured(why));
      std::vector<uint64_t>().swap(near[k]);
      continue;
    }
    traits::Cloud around = las.Read(near[k]);
    std::vector<uint64_t>().swap(near[k]);
    traits::SortMorton(around);  // the cloth's and roughness's neighbour searches run faster on a coherent cloud
    std::vector<uint32_t> inside;
    for (uint32_t i = 0; i < around.size(); ++i) {
      const Eigen::Vector3d w = around.World(i);
      if (locator.PlotOf(w.x(), w.y()) == static_cast<int>(k)) inside.push_back(i);
    }
    auto ground = traits::ClothGround(around, a.cloth);
    if (!ground) {
      std::cerr << name << ": ground: " << ground.error().message << "\n";
      results.push_back(Unmeasured("ground: " + ground.error().message));
      // Its points go to plots.ply unlabelled (the header counted them).
      traits::GroundResult none;
      none.ground.assign(around.size(), 0);
      none.height_above_ground_m.assign(around.size(), std::numeric_limits<float>::quiet_NaN());
      if (ply.is_open()) traits::WritePlyRecords(ply, Labelled(around, inside, static_cast<int>(k), PlotOutcome{}, none), extras);
      continue;
    }
    const traits::Cloud part = PlotPart(around, inside, ground->height_above_ground_m, a.count_plants);
    PlotOutcome outcome = MeasureOnePlot(part, plot, name, k, plots, a);
    if (ply.is_open()) traits::WritePlyRecords(ply, Labelled(around, inside, static_cast<int>(k), outcome, *ground), extras);
    measured += outcome.measured;
    results.push_back(std::move(outcome.result));
  }
  std::string file;
  if (!WritePlotsTable(a, *map, results, &file)) return 1;
  if (ply.is_open()) {
    ply.flush();
    if (!ply) return fail(ply_path + ": write failed; nothing was replaced");
    ply.close();
    if (auto ok = CommitTempFile(ply_path + ".tmp", ply_path); !ok) return fail(ok.error().message);
    std::cerr << "wrote " << file << " and " << ply_path << "\n";
  }
  if (measured == 0) return fail("no plot of " + a.map + " could be measured");
  return 0;
}

}  // namespace phenorig::app
