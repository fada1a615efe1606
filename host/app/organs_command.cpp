#include "organs_command.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "apply_settings.hpp"
#include "bootstrap_options.hpp"
#include "organ_bootstrap.hpp"
#include "organs_report.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/organs/labelled_truth.hpp"
#include "traits/organs/octree_baseline.hpp"
#include "traits/organs/segmentation_from_labels.hpp"
#include "traits/stats/validation.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

namespace fs = std::filesystem;

struct OrgansArgs {
  std::string cloud, species = "generic", method = "geodesic", out, format = "json", columns;
  std::vector<std::string> settings;
  BootstrapArgs bootstrap;
};

struct EvaluateArgs {
  std::string predicted, truth, format = "json", truth_columns, truth_traits;
  double match_radius_m = 0.005;
};

int Fail(const std::string& message) {
  std::cerr << "phenorig organs: " << message << "\n";
  return 1;
}

int RunOrgans(const OrgansArgs& a) {
  traits::OrganOptions options = traits::OrganOptionsFor(a.species);
  if (!ApplySettings("organs", a.settings, options)) return 2;
  const auto start = std::chrono::steady_clock::now();
  auto cloud = traits::ReadCloud(a.cloud, {.columns = a.columns});
  if (!cloud) return Fail(cloud.error().message);
  if (a.method == "octree")
    if (auto ok = options.Check(); !ok) return Fail(ok.error().message);
  auto segment = [&](const traits::Cloud& c) {
    return a.method == "octree" ? traits::SegmentationFromLabels(c, traits::OctreeBaseline(c), options.graph) : traits::SegmentOrgans(c, options);
  };
  auto seg = segment(*cloud);
  if (!seg) return Fail(a.cloud + ": " + seg.error().message);
  const traits::OrganTraits t = traits::MeasureOrganTraits(*cloud, *seg);
  nlohmann::ordered_json j = OrgansJson(t, *seg, options, a.species);
  if (a.bootstrap.draws > 0) {
    auto model = BootstrapModel(a.bootstrap, *cloud);
    if (!model) return Fail("--bootstrap: " + model.error().message);
    std::cerr << "phenorig organs: bootstrap of " << model->draws << " draws (scale sd " << model->scale_sd << ", point sd "
              << model->point_sd_m * 1000 << " mm)\n";
    auto report = [&](const traits::Cloud& c, const traits::OrganSegmentation& s) {
      return OrgansJson(traits::MeasureOrganTraits(c, s), s, options, a.species);
    };
    auto uncertainty = OrganUncertainty(*cloud, *seg, j, *model, segment, report);
    if (!uncertainty) return Fail(a.cloud + ": --bootstrap: " + uncertainty.error().message);
    j["uncertainty"] = *uncertainty;
    j["uncertainty_method"] = {{"method", "parametric bootstrap"}, {"draws", model->draws}, {"scale_sd", model->scale_sd},
                               {"point_sd_m", model->point_sd_m}, {"seed", model->seed}};
  }
  j["method"] = a.method;
  j["cloud"] = a.cloud;
  j["points"] = cloud->size();
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const fs::path dir = a.out.empty() ? fs::absolute(a.cloud).parent_path() : fs::path(a.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Fail(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  traits::Cloud labelled;
  labelled.xyz = cloud->xyz;
  labelled.rgb = cloud->rgb;
  auto& organ = labelled.scalars["organ"];
  auto& instance = labelled.scalars["instance"];
  for (size_t i = 0; i < cloud->size(); ++i) organ.push_back(static_cast<float>(seg->organ_of_point[i])), instance.push_back(static_cast<float>(seg->instance_of_point[i]));
  if (auto ok = traits::WritePly((dir / "organs.ply").string(), labelled, {{"organ", "instance"}, {traits::OrganCodesComment()}}); !ok)
    return Fail(ok.error().message);
  if (auto ok = WriteFileAtomically((dir / "organs.json").string(), j.dump(2) + "\n"); !ok) return Fail(ok.error().message);

  std::cout << (a.format == "csv" ? LeavesCsv(t) : j.dump(2) + "\n");
  std::cerr << "phenorig organs: " << t.plant.leaf_count << " leaves, " << t.plant.tiller_count << " stem(s), "
            << j["petioles"].size() << " petiole(s) in " << cloud->size() << " points; wrote "
            << (dir / "organs.ply").string() << " and organs.json\n";
  for (const std::string& n : t.notes) std::cerr << "phenorig organs: note: " << n << "\n";
  return 0;
}

Result<nlohmann::json> ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path.string() + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return Fail(ErrorCode::kInvalidArgument, path.string() + ": not JSON (" + e.what() + ")");
  }
}

// Errors of the matched leaves' traits: predicted organs.json against the truth's leaves.
nlohmann::ordered_json LeafErrors(const traits::InstanceScores& s, const nlohmann::json& predicted, const nlohmann::json& truth) {
  std::map<int, const nlohmann::json*> p_leaf, t_leaf;
  auto index = [](const nlohmann::json& j, std::map<int, const nlohmann::json*>& by_instance) {
    const auto leaves = j.find("leaves");
    if (leaves == j.end() || !leaves->is_array()) return;
    for (const auto& l : *leaves) by_instance[l.value("instance", -1)] = &l;
  };
  index(predicted, p_leaf);
  index(truth, t_leaf);
  struct Column {
    const char* prefix;
    const char* predicted_key;
    const char* truth_key;
    const char* unit;
  };
  const Column columns[] = {{"length", "length_m", "length_m", "_m"},
                            {"width", "width_m", "width_m", "_m"},
                            {"area", "mesh_area_m2", "area_m2", "_m2"},
                            {"area_075lw", "area_m2", "area_m2", "_m2"},
                            {"angle", "angle_deg", "angle_deg", "_deg"}};
  nlohmann::ordered_json out;
  int pairs = 0;
  for (const Column& c : columns) {
    std::vector<double> p, t;
    for (const auto& [pi, ti] : s.pairs) {
      const auto a = p_leaf.find(pi), b = t_leaf.find(ti);
      if (a == p_leaf.end() || b == t_leaf.end() || !a->second->contains(c.predicted_key) || !b->second->contains(c.truth_key)) continue;
      p.push_back(a->second->at(c.predicted_key).get<double>());
      t.push_back(b->second->at(c.truth_key).get<double>());
    }
    pairs = std::max(pairs, static_cast<int>(p.size()));
    auto agreement = traits::Compare(p, t);
    if (!agreement) continue;
    const std::string name = c.prefix;
    out[name + "_rmse" + c.unit] = agreement->rmse;
    out[name + "_rrmse"] = agreement->rrmse;
    out[name + "_bias" + c.unit] = agreement->bias;
    out[name + "_r2"] = agreement->r2;
  }
  out["leaves_compared"] = pairs;
  return out;
}

int RunEvaluate(const EvaluateArgs& a) {
  const fs::path predicted_ply = fs::is_directory(a.predicted) ? fs::path(a.predicted) / "organs.ply" : fs::path(a.predicted);
  auto predicted = traits::ReadLabelledTruth(predicted_ply.string());
  if (!predicted) return Fail(predicted.error().message);
  if (predicted->points.organ.empty()) return Fail(predicted_ply.string() + ": no 'organ' field: is this an organs.ply?");
  auto truth = traits::ReadLabelledTruth(a.truth, {.columns = a.truth_columns});
  if (!truth) return Fail(truth.error().message);
  const traits::OrganEvaluation e = traits::EvaluateOrgans(predicted->points, truth->points, a.match_radius_m);

  nlohmann::ordered_json j;
  j["semantic_iou"] = e.semantic_iou;
  const traits::InstanceScores& s = e.instances;
  j["instances"] = {{"truth", s.truth}, {"predicted", s.predicted}, {"matched", s.matched}, {"precision", s.precision},
                    {"recall", s.recall}, {"f_score", s.f_score}, {"mean_iou", s.mean_iou}};
  j["instances_only"] = e.instances_only;
  j["truth_source"] = truth->source;
  j["points_unmatched"] = e.points_unmatched;
  // Per-leaf traits, where organs.json lies beside the prediction and the truth's traits are known.
  const fs::path organs_json = predicted_ply.parent_path() / "organs.json";
  const fs::path truth_json = a.truth_traits.empty() ? fs::path(a.truth).parent_path() / "ground_truth.json" : fs::path(a.truth_traits);
  if (fs::exists(organs_json) && fs::exists(truth_json)) {
    auto pj = ReadJson(organs_json);
    auto tj = ReadJson(truth_json);
    if (!pj) return Fail(pj.error().message);
    if (!tj) return Fail(tj.error().message);
    j["leaf_errors"] = LeafErrors(s, *pj, *tj);
    nlohmann::ordered_json plant;
    for (const char* key : {"leaf_count", "tiller_count", "haun_stage", "plant_height_pulled_m", "cotyledon_node_height_m"}) {
      const nlohmann::json& p = (*pj)["plant"];
      if (p.contains(key) && tj->contains(key)) plant[key] = {{"predicted", p[key]}, {"truth", (*tj)[key]}};
    }
    j["plant"] = plant;
  }
  j["notes"] = e.notes;
  if (a.format == "csv") {
    std::cout << "class,iou\n";
    for (const auto& [c, iou] : e.semantic_iou) std::cout << c << ',' << iou << '\n';
    std::cout << "instances_truth,instances_predicted,matched,precision,recall,f_score,mean_iou\n"
              << s.truth << ',' << s.predicted << ',' << s.matched << ',' << s.precision << ',' << s.recall << ',' << s.f_score << ','
              << s.mean_iou << '\n';
  } else {
    std::cout << j.dump(2) << "\n";
  }
  for (const std::string& n : e.notes) std::cerr << "phenorig organs evaluate: note: " << n << "\n";
  return 0;
}

}  // namespace

void AddOrgansCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<OrgansArgs>();
  CLI::App* c = app.add_subcommand("organs",
                                   "Stems, petioles and leaves of one plant cloud (metric, levelled, z up, base at the origin), "
                                   "with each leaf's length, width, area, angle, insertion and rank; writes organs.ply and organs.json");
  c->add_option("cloud", args->cloud, "Point cloud: .ply, .pcd, .xyz, .csv or .txt");
  std::vector<std::string> species(std::begin(traits::kOrganSpecies), std::end(traits::kOrganSpecies));
  c->add_option("--species", args->species,
                "soybean (trifoliate leaves), cotton, wheat, maize, sorghum (grasses: no petioles; maize and sorghum: "
                "stems up to 12 mm thick) or generic")
      ->check(CLI::IsMember(species))
      ->capture_default_str();
  c->add_option("--method", args->method,
                "geodesic (the level-set tree below) or octree (Duan et al. 2016: connected components of a 4 mm octree "
                "level merged by topology; organs part only where the scan left gaps between them)")
      ->check(CLI::IsMember({"geodesic", "octree"}))
      ->capture_default_str();
  c->add_option("--out", args->out, "Folder for organs.ply and organs.json (default: the cloud's folder)");
  c->add_option("--format", args->format, "Standard output: json (organs.json) or csv (one row per leaf)")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  c->add_option("--columns", args->columns, "Column spec of a text cloud, e.g. x,y,z,r,g,b");
  AddBootstrapOptions(c, args->bootstrap, "plant-level and leaf trait (leaf_count, haun_stage, each leaf's length_m, ...)",
                      "each draw segmented afresh, its leaves matched to the scan's by the points they share; organs.json: "
                      "\"uncertainty\": {\"plant\": {...}, \"leaves\": [{\"instance\", \"draws_matched\", ...}]}");
  c->add_option("--set", args->settings,
                "Change a setting, name=value: node_grid_m (0.002), link_radius_m (0.005), bridge_max_m (0.03), "
                "base_radius_m (0.03), normal_penalty (3), slice_m (0.004), tube_max_radius_m (0.005), thin_radius_m "
                "(0.0025), min_roundness (0.3), petiole_min_length_m (0.01), leaf_min_length_m (0.015), crown_height_m (0.04), "
                "junction_m (0.012), "
                "split_leaflets (0; 1 for soybean: a leaf with several tips, each standing 8 mm and a quarter of the "
                "leaf's reach above where they part, is that many leaflets)");
  c->footer(
      "Method: the cloud's 2 mm cells joined to neighbours within 5 mm form a graph; the geodesic distance from the base "
      "(the lowest point nearest the z axis) cut into 4 mm level sets gives a tree of slices (Verroust and Lazarus 2000). "
      "Stems are chains of thin round slices going up; what leaves a stem is a petiole while it stays thin, and each "
      "sizeable branch after that is a leaf. Per leaf (Duan et al. 2016): midrib = the centroids of the leaf's own level "
      "sets, length = its arc length, width = 2 x the greatest 90th-percentile distance from it / 0.9, area_m2 = 0.75 "
      "length width, mesh_area_m2 = the leaf unrolled along its midrib meshed by a 2D alpha shape, angle = base to the "
      "midrib's midpoint against the horizontal. Haun stage (Haun 1973) = n - 1 + L_n / L_(n-1) over the main stem's ranks.");

  auto eval = std::make_shared<EvaluateArgs>();
  CLI::App* e = c->add_subcommand("evaluate", "Compare a segmentation (organs.ply, or its folder) with labelled truth");
  e->add_option("predicted", eval->predicted, "organs.ply, or the folder holding it (and organs.json)")->required();
  e->add_option("truth", eval->truth,
                "Labelled truth: a cloud with organ and instance fields (plant-synth), or one label per organ "
                "(a 'label' or 'instance' field; a text cloud with --truth-columns x,y,z,label), or a PLY mesh with one "
                "colour per organ (face or vertex colours; its surface is sampled every millimetre)")
      ->required();
  e->add_option("--truth-columns", eval->truth_columns, "Column spec of a text truth cloud, e.g. x,y,z,label");
  e->add_option("--truth-traits", eval->truth_traits, "The truth's per-leaf traits (default: ground_truth.json beside the truth)");
  e->add_option("--match-radius", eval->match_radius_m, "A predicted point takes the nearest truth point's label within this (m)")
      ->capture_default_str();
  e->add_option("--format", eval->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  e->callback([eval, exit_code] { *exit_code = RunEvaluate(*eval); });
  c->callback([c, args, exit_code] {
    if (c->got_subcommand("evaluate")) return;
    if (args->cloud.empty()) {
      std::cerr << "phenorig organs: a cloud is required (phenorig organs CLOUD, or phenorig organs evaluate PREDICTED TRUTH)\n";
      *exit_code = 2;
      return;
    }
    *exit_code = RunOrgans(*args);
  });
}

}  // namespace phenorig::app
