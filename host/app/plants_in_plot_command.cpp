// `phenorig plants-in-plot CLOUD --out DIR`: every plant of a row or plot as its own instance
// (Liu et al. 2026), with its location and traits; `phenorig plants-in-plot evaluate PREDICTED
// TRUTH`: a labelled result against labelled truth, beside DBSCAN, Euclidean clustering and
// HDBSCAN run on the same cloud.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "apply_settings.hpp"
#include "field_commands.hpp"
#include "json_csv.hpp"
#include "traits/field/cloth_ground.hpp"
#include "traits/field/instance_baselines.hpp"
#include "traits/field/instance_evaluation.hpp"
#include "traits/field/instance_traits.hpp"
#include "traits/field/plant_instances.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/organs/organ_segmentation.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

struct SegmentArgs {
  std::string cloud, out, columns, rows_along = "auto", species = "cotton", method = "attachment";
  std::vector<std::string> settings;
  traits::ClothOptions cloth;
  traits::PlotOutlierOptions outliers;
  bool no_hue = false;
};

struct EvaluateArgs {
  std::string predicted, truth, format = "json";
  double tolerance = 0.1;
};

// The table's keys (a contract: scripts read them by name), then what helps to read them.
const std::vector<std::string> kPlantKeys = {"instance", "x", "y", "height_m", "cotyledon_node_height_m", "leaf_count",
                                             "leaf_area_m2", "row", "points"};

nlohmann::ordered_json Number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

// Which axis the rows run along: the one that the step from each plant to its nearest
// neighbour mostly follows (plants in a row stand closer than rows do).
char RowAxis(const std::vector<traits::PlantInstance>& plants) {
  int along_x = 0, along_y = 0;
  for (size_t i = 0; i < plants.size(); ++i) {
    double best = INFINITY;
    Eigen::Vector2d step(0, 0);
    for (size_t j = 0; j < plants.size(); ++j)
      if (j != i && (plants[j].location - plants[i].location).squaredNorm() < best)
        best = (plants[j].location - plants[i].location).squaredNorm(), step = plants[j].location - plants[i].location;
    (std::abs(step.x()) >= std::abs(step.y()) ? along_x : along_y)++;
  }
  return along_x >= along_y ? 'x' : 'y';
}

// Each plant's row: plants sorted across the rows, a new row where the gap across is wider than
// half the largest gap (and at least 10 cm). Returns the new order (row by row, along each row)
// and each plant's row in it.
std::vector<size_t> OrderByRows(const std::vector<traits::PlantInstance>& plants, char axis, std::vector<int>* row_of) {
  const int along = axis == 'x' ? 0 : 1, across = 1 - along;
  std::vector<size_t> order(plants.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return plants[a].location[across] < plants[b].location[across]; });
  double widest = 0;
  for (size_t k = 1; k < order.size(); ++k)
    widest = std::max(widest, plants[order[k]].location[across] - plants[order[k - 1]].location[across]);
  std::vector<int> row(plants.size(), 0);
  int current = 0;
  for (size_t k = 1; k < order.size(); ++k) {
    const double gap = plants[order[k]].location[across] - plants[order[k - 1]].location[across];
    if (gap > std::max(0.1, widest / 2)) ++current;
    row[order[k]] = current;
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return row[a] != row[b] ? row[a] < row[b] : plants[a].location[along] < plants[b].location[along];
  });
  row_of->clear();
  for (size_t i : order) row_of->push_back(row[i]);
  return order;
}

int RunSegment(const SegmentArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig plants-in-plot: " << m << "\n";
    return 1;
  };
  traits::InstanceOptions options = traits::InstanceOptionsFor(a.species);
  options.method = a.method == "region-growing" ? traits::InstanceMethod::kRegionGrowing : traits::InstanceMethod::kAttachment;
  if (!ApplySettings("plants-in-plot", a.settings, options)) return 1;
  if (auto ok = a.cloth.Check(); !ok) return fail(ok.error().message);
  auto cloud = ReadFieldCloud(a.cloud, a.columns);
  if (!cloud) return fail(cloud.error().message);
  // Everything below runs on the inliers; the outliers stay in plants.ply, marked, so that it
  // holds the input's points in their order.
  traits::ClothOptions cloth = a.cloth;
  cloth.hue = !a.no_hue;
  auto plot_instances = traits::FindPlantInstances(*cloud, cloth, options, a.outliers);
  if (!plot_instances) return fail(a.cloud + ": " + plot_instances.error().message);
  const traits::Cloud& plot = plot_instances->plot;
  const std::vector<uint32_t>& input_index = plot_instances->input_index;
  const traits::GroundResult& ground = plot_instances->ground;
  const traits::InstanceSegmentation& found = plot_instances->instances;
  std::fprintf(stderr, "outliers: %zu of %zu points (k %d, ratio %.1f), %.2f s\n", cloud->size() - plot.size(), cloud->size(), a.outliers.k,
               a.outliers.ratio, plot_instances->outlier_s);
  std::fprintf(stderr,
               "ground: %zu of %zu points%s, %zu stray points under the soil passed over, moved up %.1f mm to the soil's middle "
               "(its SD %.1f mm), %.2f s\n",
               ground.ground_points, plot.size(), cloth.hue && plot.has_rgb() ? " (by height and hue)" : "", ground.low_points_passed_over,
               ground.soil_offset_m * 1000, ground.soil_noise_m * 1000, plot_instances->ground_s);
  const Eigen::Vector3d origin = cloud->origin;
  if (options.method == traits::InstanceMethod::kRegionGrowing)
    std::fprintf(stderr, "instances: %zu plants, %zu voxels claimed by several (%zu settled by a plane), %zu settled by paths, %.2f s\n",
                 found.plants.size(), found.claimed_by_several, found.settled_by_plane, found.settled_by_path, plot_instances->instance_s);
  else
    std::fprintf(stderr, "instances: %zu plants, %zu surfaces (%zu entered by a plant's line, %zu of them by several, %zu continuing another), %zu voxels settled by paths, %.2f s\n",
                 found.plants.size(), found.surfaces, found.surfaces_attached, found.surfaces_shared, found.surfaces_continued,
                 found.settled_by_path, plot_instances->instance_s);
  for (const auto& note : found.notes) std::cerr << a.cloud << ": " << note << "\n";

  const char axis = a.rows_along == "auto" ? RowAxis(found.plants) : a.rows_along[0];
  std::vector<int> row;
  const std::vector<size_t> order = OrderByRows(found.plants, axis, &row);
  std::vector<int> number(found.plants.size());
  for (size_t k = 0; k < order.size(); ++k) number[order[k]] = static_cast<int>(k);
  std::vector<std::vector<uint32_t>> members(found.plants.size());
  for (uint32_t i = 0; i < plot.size(); ++i)
    if (found.instance_of_point[i] >= 0) members[static_cast<size_t>(found.instance_of_point[i])].push_back(i);

  const auto t2 = std::chrono::steady_clock::now();
  std::vector<nlohmann::ordered_json> rows;
  nlohmann::ordered_json notes = found.notes;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t p = order[k];
    const traits::FieldPlantTraits t = traits::MeasureFieldPlant(plot, members[p], ground.height_above_ground_m, found.leaf_of_point, found.plants[p],
                                                                 static_cast<int>(k), a.species);
    for (const auto& note : t.notes) notes.push_back("plant " + std::to_string(k) + ": " + note);
    rows.push_back({{"instance", static_cast<int>(k)}, {"x", origin.x() + t.location.x()}, {"y", origin.y() + t.location.y()},
                    {"height_m", Number(t.height_m)}, {"cotyledon_node_height_m", Number(t.cotyledon_node_height_m)},
                    {"leaf_count", t.leaf_count}, {"leaf_area_m2", Number(t.leaf_area_m2)}, {"row", row[k]}, {"points", t.points}});
    if ((k + 1) % 10 == 0 || k + 1 == order.size())
      std::fprintf(stderr, "traits: %zu of %zu plants, %.2f s\n", k + 1, order.size(), Since(t2));
  }

  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec) return fail(a.out + ": cannot create the folder (" + ec.message() + ")");
  if (auto ok = WriteFileAtomically(a.out + "/plants.csv", JsonRowsCsv(kPlantKeys, rows)); !ok) return fail(ok.error().message);
  nlohmann::ordered_json parameters;
  for (const auto& [name, value] : options.Echo()) parameters[name] = value;
  parameters["method"] = a.method;
  parameters["rows_along"] = std::string(1, axis);
  parameters["species"] = a.species;
  parameters["outlier_neighbours"] = a.outliers.k;
  parameters["outlier_ratio"] = a.outliers.ratio;
  nlohmann::ordered_json doc = {{"plants", rows}, {"parameters", parameters}, {"notes", notes}};
  if (auto ok = WriteFileAtomically(a.out + "/plants.json", doc.dump(2) + "\n"); !ok) return fail(ok.error().message);
  // The labels, back on the input's points: an outlier is in no plant and not ground, its
  // height above the cloth where the cloth is.
  std::vector<float> instance(cloud->size(), -1), is_ground(cloud->size(), 0), outlier(cloud->size(), 1), height(cloud->size());
  for (size_t k = 0; k < plot.size(); ++k) {
    const uint32_t i = input_index[k];
    if (found.instance_of_point[k] >= 0) instance[i] = static_cast<float>(number[static_cast<size_t>(found.instance_of_point[k])]);
    is_ground[i] = ground.ground[k];
    height[i] = ground.height_above_ground_m[k];
    outlier[i] = 0;
  }
  for (size_t i = 0; i < cloud->size(); ++i)
    if (outlier[i] > 0) {
      const Eigen::Vector3d w = cloud->World(i);
      height[i] = static_cast<float>(w.z() - ground.model.HeightAt(w.x(), w.y()));
    }
  cloud->scalars["instance"] = std::move(instance);
  cloud->scalars["ground"] = std::move(is_ground);
  cloud->scalars["outlier"] = std::move(outlier);
  cloud->scalars["height_above_ground_m"] = std::move(height);
  if (auto ok = traits::WriteCloud(a.out + "/plants.ply", *cloud, {{"instance", "ground", "outlier"}, {}}); !ok) return fail(ok.error().message);
  std::cerr << "wrote " << a.out << "/plants.ply, plants.csv and plants.json: " << rows.size() << " plants\n";
  return rows.empty() ? 1 : 0;
}

nlohmann::ordered_json ScoresJson(const traits::InstanceScores& s) {
  return {{"truth", s.truth}, {"predicted", s.predicted}, {"tp", s.tp},           {"fp", s.fp}, {"fn", s.fn},
          {"precision", s.precision}, {"recall", s.recall}, {"f_score", s.f_score}, {"iou", s.iou}};
}

Result<std::vector<int>> Labels(const traits::Cloud& cloud, const std::string& path, const std::string& field) {
  const auto it = cloud.scalars.find(field);
  if (it == cloud.scalars.end()) return Fail(ErrorCode::kInvalidArgument, path + ": has no '" + field + "' field (an integer per point, -1 for ground)");
  std::vector<int> out;
  out.reserve(it->second.size());
  for (size_t i = 0; i < it->second.size(); ++i) {
    const float v = it->second[i];
    if (!std::isfinite(v) || v != std::floor(v) || v < -1)
      return Fail(ErrorCode::kInvalidArgument, path + ": point " + std::to_string(i) + ": '" + field + "' is " + std::to_string(v) +
                                                   ", not an instance (a whole number, -1 for ground)");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

int RunEvaluate(const EvaluateArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig plants-in-plot evaluate: " << m << "\n";
    return 1;
  };
  if (!(a.tolerance >= 0 && a.tolerance < 0.5)) return fail("--tolerance must be at least 0 and under 0.5");
  auto predicted = traits::ReadCloud(a.predicted);
  if (!predicted) return fail(predicted.error().message);
  auto truth = traits::ReadCloud(a.truth);
  if (!truth) return fail(truth.error().message);
  if (predicted->size() != truth->size())
    return fail(a.predicted + " has " + std::to_string(predicted->size()) + " points and " + a.truth + " " + std::to_string(truth->size()) +
                ": both must hold the same points, in the same order");
  for (size_t i : {size_t{0}, predicted->size() / 2, predicted->size() - 1})
    if (!predicted->empty() && (predicted->World(i) - truth->World(i)).norm() > 1e-3)
      return fail("point " + std::to_string(i) + " lies at different places in " + a.predicted + " and " + a.truth +
                  ": both must hold the same points, in the same order");
  auto p = Labels(*predicted, a.predicted, "instance");
  if (!p) return fail(p.error().message);
  auto t = Labels(*truth, a.truth, "instance");
  if (!t) return fail(t.error().message);

  const traits::InstanceScores ours = traits::ScoreInstances(*t, *p, a.tolerance);
  // The baselines see the same plant points: not the predicted cloud's ground or outliers (else
  // not the cloth's ground).
  std::vector<uint8_t> not_plant(predicted->size(), 0);
  if (const auto it = predicted->scalars.find("ground"); it != predicted->scalars.end()) {
    const auto outlier = predicted->scalars.find("outlier");
    for (size_t i = 0; i < not_plant.size(); ++i)
      not_plant[i] = it->second[i] > 0.5f || (outlier != predicted->scalars.end() && outlier->second[i] > 0.5f);
  } else {
    auto cloth = traits::ClothGround(*predicted, {});
    if (!cloth) return fail(a.predicted + ": " + cloth.error().message);
    not_plant = cloth->ground;
  }
  nlohmann::ordered_json out = ScoresJson(ours);
  const traits::PointDensities density = traits::PlantPointDensities(*predicted, not_plant);
  out["surface_density_per_m2"] = Number(density.per_m2);
  out["volume_density_per_m3"] = Number(density.per_m3);
  out["tolerance"] = a.tolerance;
  nlohmann::ordered_json baselines;
  std::vector<std::pair<std::string, traits::InstanceScores>> table{{"ours", ours}};
  for (const traits::BaselineResult& b : traits::RunInstanceBaselines(*predicted, not_plant)) {
    const traits::InstanceScores s = traits::ScoreInstances(*t, b.instance_of_point, a.tolerance);
    nlohmann::ordered_json block = ScoresJson(s);
    nlohmann::ordered_json parameters;
    for (const auto& [name, value] : b.parameters) parameters[name] = value;
    block["parameters"] = parameters;
    block["seconds"] = b.seconds;
    baselines[b.name] = block;
    table.emplace_back(b.name, s);
  }
  out["baselines"] = baselines;
  if (a.format == "csv") {
    std::vector<nlohmann::ordered_json> rows;
    for (const auto& [name, s] : table) {
      nlohmann::ordered_json r = {{"method", name}};
      r.update(ScoresJson(s));
      rows.push_back(r);
    }
    std::vector<std::string> columns{"method"};
    const nlohmann::ordered_json keys = ScoresJson({});
    for (const auto& [key, value] : keys.items()) columns.push_back(key);  // the JSON's keys, in its order
    std::cout << JsonRowsCsv(columns, rows);
  } else {
    std::cout << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

void AddPlantsInPlotCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<SegmentArgs>();
  // The hue (HCSF) is set once the cloud shows whether it has colours.
  a->cloth = traits::InstanceGroundOptions(false);
  CLI::App* c = app.add_subcommand(
      "plants-in-plot",
      "Every plant of a row or plot as its own instance (Liu et al. 2026: outliers removed, the ground by cloth, stems "
      "found in a height layer, grown within a constraint by distance and normals, overlaps settled by local planes), "
      "with its location and traits; writes plants.ply (integer instance, -1 for ground, outliers and unassigned, "
      "ground and outlier), plants.csv and plants.json (instance, x, "
      "y, height_m, cotyledon_node_height_m, leaf_count, leaf_area_m2, row, points)");
  c->add_option("cloud", a->cloud, "The plot's cloud (.las, .ply, .pcd, .xyz, .csv), z up");
  c->add_option("--out", a->out, "Folder for plants.ply, plants.csv and plants.json");
  c->add_option("--rows-along", a->rows_along, "The rows' direction: x, y, or auto (from the plants' spacing)")
      ->check(CLI::IsMember({"x", "y", "auto"}))
      ->capture_default_str();
  c->add_option("--method", a->method,
                "attachment (leaves go to the plant whose petiole or stem enters them) or region-growing (Liu et al. 2026's "
                "growth by distance and normals within each plant's constraint, overlaps settled by local planes)")
      ->check(CLI::IsMember({"attachment", "region-growing"}))
      ->capture_default_str();
  c->add_option("--species", a->species,
                "The species' settings: the constraint's angle (wheat 60, maize and sorghum 70 degrees, else 35) and the organ step's")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(traits::kOrganSpecies), std::end(traits::kOrganSpecies))))
      ->capture_default_str();
  c->add_option("--set", a->settings,
                "name=value: layer_low_m, layer_high_m (the localisation layer above the ground), eps_m (0: from the data), "
                "min_points, min_stem_points, cylinder_radius_m, cone_angle_deg, growth_distance_m, normal_cos, "
                "overlap_radius_m, curvature_sd, plane_distance_m, voxel_m");
  c->add_option("--columns", a->columns, "Column spec of a text cloud, e.g. x,y,z,r,g,b");
  c->add_option("--ground-resolution", a->cloth.resolution_m, "The ground's cloth grid step, metres")->capture_default_str();
  c->add_option("--class-threshold", a->cloth.class_threshold_m, "A point this close to the cloth (m) is ground")->capture_default_str();
  c->add_option("--stray-gap", a->cloth.stray_gap_m,
                "A cell's lowest point this far (m) under its next is a stray the cloth does not rest on (0: the paper's rule, "
                "the lowest point)")
      ->capture_default_str();
  c->add_option("--outlier-neighbours", a->outliers.k,
                "Outlier removal before the ground: neighbours (0: none; outliers stay in plants.ply with outlier 1)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--outlier-ratio", a->outliers.ratio,
                "Outlier removal's threshold: a point whose mean distance to its neighbours is this many times their own is an outlier")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_flag("--no-hue", a->no_hue, "Find the ground by height alone, even where the cloud has colours");

  auto e = std::make_shared<EvaluateArgs>();
  CLI::App* ev = c->add_subcommand("evaluate",
                                   "Compare plant instances with labelled truth (two PLY clouds of the same points, each with an integer "
                                   "instance field, -1 for ground): TP, FP, FN, precision, recall, F-score and IoU, for the result "
                                   "and for DBSCAN, Euclidean clustering and HDBSCAN run on its plant points");
  ev->add_option("predicted", e->predicted, "plants.ply, or any labelled cloud")->required();
  ev->add_option("truth", e->truth, "The truth: plant-synth's field.ply, or a labelled cloud")->required();
  ev->add_option("--format", e->format, "json or csv (one line per method)")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  ev->add_option("--tolerance", e->tolerance, "The fraction of a plant its instance may miss, or hold of others, for a TP")->capture_default_str();
  ev->callback([e, exit_code] { *exit_code = RunEvaluate(*e); });
  c->callback([c, a, exit_code] {
    if (c->got_subcommand("evaluate")) return;
    if (a->cloud.empty() || a->out.empty()) {
      std::cerr << "phenorig plants-in-plot: a cloud and --out are required (phenorig plants-in-plot CLOUD --out DIR, or "
                   "phenorig plants-in-plot evaluate PREDICTED TRUTH)\n";
      *exit_code = 2;
      return;
    }
    *exit_code = RunSegment(*a);
  });
}

}  // namespace phenorig::app
