#include "traits_command.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "apply_settings.hpp"
#include "bootstrap_options.hpp"
#include "traits/io/cloud_io.hpp"
#include "traits/measure/canopy_parameters.hpp"
#include "traits/measure/platform_traits.hpp"
#include "traits/measure/presets.hpp"
#include "traits/measure/trait_uncertainty.hpp"
#include "util/atomic_file.hpp"

namespace phenorig::app {

namespace {

struct TraitsArgs {
  std::string cloud;
  std::string format = "json";
  std::vector<std::string> settings;
  std::string columns;
  bool refuse_non_finite = false;
  std::string preset;
  double reference_size_m = 0;
  std::string truth;  // ground_truth.json (plant-synth, rig-sim): print it and the error alongside
  std::string out;    // write the JSON or CSV here (atomically) instead of to standard output
  BootstrapArgs bootstrap;
};

int Fail(const std::string& message) {
  std::cerr << "phenorig traits: " << message << "\n";
  return 1;
}

// The command's JSON or CSV: to standard output, or whole to the --out file.
int Emit(const TraitsArgs& a, const std::string& text) {
  if (a.out.empty()) {
    std::cout << text;
    return 0;
  }
  if (auto ok = WriteFileAtomically(a.out, text); !ok) return Fail(ok.error().message);
  return 0;
}

Result<traits::Cloud> Load(const char* command, const TraitsArgs& a, traits::ReadReport& report) {
  auto cloud = traits::ReadCloud(a.cloud, {.drop_non_finite = !a.refuse_non_finite, .columns = a.columns}, &report);
  if (const std::string dropped = traits::DroppedSummary(report); cloud && !dropped.empty())
    std::cerr << "phenorig " << command << ": " << dropped << "\n";
  return cloud;
}

int Run(const TraitsArgs& a) {
  traits::CanopyOptions options;
  if (!ApplySettings("traits", a.settings, options)) return 2;
  traits::ReadReport report;
  auto cloud = Load("traits", a, report);
  if (!cloud) return Fail(cloud.error().message);
  std::vector<traits::PresetStep> steps;
  if (a.preset == "soybean") {
    traits::SoybeanPreset preset;
    if (a.reference_size_m > 0) preset.reference_size_m = a.reference_size_m;
    auto done = traits::ApplySoybeanPreset(*cloud, preset);
    if (!done) return Fail(a.cloud + ": --preset soybean: " + done.error().message);
    steps = *done;
  }
  auto measured = traits::MeasureCanopy(*cloud, options);
  if (!measured) return Fail(a.cloud + ": " + measured.error().message);
  traits::PerturbationModel model;
  std::map<std::string, traits::TraitSpread> spread;
  if (a.bootstrap.draws > 0) {
    auto m = BootstrapModel(a.bootstrap, *cloud);
    if (!m) return Fail("--bootstrap: " + m.error().message);
    model = *m;
    std::cerr << "phenorig traits: bootstrap of " << model.draws << " draws (scale sd " << model.scale_sd << ", point sd "
              << model.point_sd_m * 1000 << " mm)\n";
    auto s = traits::PerturbedCanopySpread(*cloud, options, model);
    if (!s) return Fail(a.cloud + ": --bootstrap: " + s.error().message);
    spread = *s;
  }
  auto sd_of = [&](const std::string& key) -> std::optional<double> {
    const auto at = spread.find(key);
    if (at == spread.end()) return std::nullopt;
    return at->second.sd;
  };

  if (a.format == "table") {
    nlohmann::json truth;
    if (!a.truth.empty()) {
      std::ifstream in(a.truth);
      try {
        truth = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception& e) {
        return Fail(a.truth + ": not a ground-truth JSON file (" + e.what() + ")");
      }
    }
    std::printf("%s: %zu points\n", a.cloud.c_str(), cloud->size());
    std::printf("%-28s %12s %-4s", "trait", "measured", "unit");
    if (!truth.is_null()) std::printf(" %12s %12s %8s", "truth", "error", "error %");
    std::printf("\n");
    for (const auto& t : *measured) {
      if (!t.computed()) {
        std::printf("%-28s %12s %-4s %s\n", t.key.c_str(), "n/a", t.unit.c_str(), t.reason.c_str());
        continue;
      }
      std::printf("%-28s %12.6g %-4s", t.key.c_str(), t.value, t.unit.c_str());
      if (truth.contains(t.key) && truth[t.key].is_number()) {
        const double g = truth[t.key].get<double>();
        std::printf(" %12.6g %+12.6g %+7.2f%%", g, t.value - g, g != 0 ? 100 * (t.value - g) / g : 0.0);
      }
      std::printf("\n");
    }
    return 0;
  }
  if (a.format == "csv") {
    std::string header = "input,points", row = a.cloud + "," + std::to_string(cloud->size());
    for (const auto& t : *measured) {
      header += "," + t.key;
      char value[32] = "";  // an empty cell for a parameter that cannot be computed
      if (t.computed()) std::snprintf(value, sizeof value, "%.9g", t.value);
      row += std::string(",") + value;
    }
    if (a.bootstrap.draws > 0)
      for (const auto& t : *measured) {
        header += "," + t.key + "_sd";
        char value[32] = "";
        if (const auto sd = sd_of(t.key)) std::snprintf(value, sizeof value, "%.9g", *sd);
        row += std::string(",") + value;
      }
    for (const auto& [name, value] : options.Echo()) {
      header += ",param_" + name;
      row += "," + std::to_string(value);
    }
    return Emit(a, header + "\n" + row + "\n");
  }
  nlohmann::ordered_json j;
  j["input"] = a.cloud;
  j["points"] = cloud->size();
  j["non_finite_dropped"] = report.non_finite_dropped;
  j["far_dropped"] = report.far_dropped;
  nlohmann::ordered_json units, not_computed = nlohmann::ordered_json::object();
  for (const auto& t : *measured) {
    j[t.key] = t.computed() ? nlohmann::ordered_json(t.value) : nlohmann::ordered_json(nullptr);
    units[t.key] = t.unit;
    if (!t.computed()) not_computed[t.key] = t.reason;
  }
  j["units"] = units;
  j["not_computed"] = not_computed;  // key: why it has no value
  if (a.bootstrap.draws > 0) {
    nlohmann::ordered_json sd;
    for (const auto& t : *measured) sd[t.key] = sd_of(t.key) ? nlohmann::ordered_json(*sd_of(t.key)) : nlohmann::ordered_json(nullptr);
    j["uncertainty"] = sd;  // key: one standard deviation, in the trait's unit
    j["uncertainty_method"] = {{"method", "parametric bootstrap"}, {"draws", model.draws}, {"scale_sd", model.scale_sd},
                               {"point_sd_m", model.point_sd_m}, {"seed", model.seed}};
  }
  nlohmann::ordered_json params;
  for (const auto& [name, value] : options.Echo()) params[name] = value;
  if (!a.preset.empty()) params["preset"] = a.preset;
  j["parameters"] = params;
  if (!steps.empty()) {
    j["preprocessing"] = nlohmann::ordered_json::array();
    for (const auto& s : steps)
      j["preprocessing"].push_back({{"step", s.step}, {"points_before", s.points_before}, {"points_after", s.points_after},
                                    {"detail", s.detail}});
  }
  return Emit(a, j.dump(2) + "\n");
}

int RunPlatform(const TraitsArgs& a) {
  traits::PlatformOptions options;
  if (!ApplySettings("platform", a.settings, options)) return 2;
  traits::ReadReport report;
  auto cloud = Load("platform", a, report);
  if (!cloud) {
    std::cerr << "phenorig platform: " << cloud.error().message << "\n";
    return 1;
  }
  auto plots = traits::MeasurePlatform(*cloud, options);
  if (!plots) {
    std::cerr << "phenorig platform: " << a.cloud << ": " << plots.error().message << "\n";
    return 1;
  }
  if (a.format == "csv") {
    std::printf("subplot,from_m,to_m,points,ground_z_m,plant_height_m,total_leaf_area_m2,sector_area_m2,lai,"
                "projected_leaf_area_m2,leaf_inclination,note\n");
    for (const auto& p : *plots)
      std::printf("%d,%.6g,%.6g,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s\n", p.index, p.from_m, p.to_m, p.points,
                  p.ground_z_m, p.plant_height_m, p.total_leaf_area_m2, p.sector_area_m2, p.lai,
                  p.projected_leaf_area_m2, p.leaf_inclination, p.note.c_str());
    return 0;
  }
  nlohmann::ordered_json j;
  j["input"] = a.cloud;
  j["points"] = cloud->size();
  j["subplots"] = nlohmann::ordered_json::array();
  for (const auto& p : *plots)
    j["subplots"].push_back({{"subplot", p.index}, {"from_m", p.from_m}, {"to_m", p.to_m}, {"points", p.points},
                             {"ground_z_m", p.ground_z_m}, {"plant_height_m", p.plant_height_m},
                             {"total_leaf_area_m2", p.total_leaf_area_m2}, {"sector_area_m2", p.sector_area_m2},
                             {"lai", p.lai}, {"projected_leaf_area_m2", p.projected_leaf_area_m2},
                             {"leaf_inclination", p.leaf_inclination}, {"note", p.note}});
  nlohmann::ordered_json params;
  for (const auto& [name, value] : options.Echo()) params[name] = value;
  j["parameters"] = params;
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void AddPlatformCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TraitsArgs>();
  CLI::App* c = app.add_subcommand("platform", "Sensor-platform traits per sub-plot (LeasyScan / PlantEye clouds; Shreeshan et al. 2020)");
  c->add_option("cloud", args->cloud, "Point cloud: .ply (PlantEye's x y z intensity xpos profile too), .pcd, .xyz, .csv")->required();
  c->add_option("--format", args->format, "Output format")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  c->add_option("--set", args->settings,
                "Change a setting, name=value: axis (0 x, 1 y), box_length_m (0.05), step_m (0.01), split_ratio (0.25), "
                "ground_distance_m (0.01), top_fraction (0.1), voxel_xy_m (0.005), voxel_z_m (0.005), sector_area_m2 "
                "(0: each sub-plot's xy extent)");
  c->add_option("--columns", args->columns, "Column spec of a text cloud");
  c->add_flag("--refuse-nan", args->refuse_non_finite, "Fail on NaN or infinite coordinates instead of dropping them");
  c->footer(
      "Sub-plots: a box of box_length_m slides along the axis in steps of step_m; a sub-plot ends in the valley where "
      "its point count falls below split_ratio of the maximum before it.\nGround: the lowest horizontal RANSAC plane; "
      "G = mean z of its points, which are then removed.\nplant_height_m = |H - G|, H the mean of the top_fraction "
      "highest z.\ntotal_leaf_area_m2 = occupied voxels x voxel_xy_m^2; lai = total / sector area.\n"
      "projected_leaf_area_m2 = occupied xy cells x voxel_xy_m^2; leaf_inclination = total / projected.");
  c->callback([args, exit_code] { *exit_code = RunPlatform(*args); });
}

void AddTraitsCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TraitsArgs>();
  CLI::App* c = app.add_subcommand("traits", "Canopy parameters of one plant cloud (metric, levelled, z up, base at z = 0)");
  c->add_option("cloud", args->cloud, "Point cloud: .ply, .pcd, .xyz, .csv or .txt")->required();
  c->add_option("--format", args->format, "Output format: json, csv, or a table for people")
      ->check(CLI::IsMember({"json", "csv", "table"}))
      ->capture_default_str();
  c->add_option("--truth", args->truth, "With --format table: a ground_truth.json (plant-synth, rig-sim) to compare with");
  c->add_option("--out", args->out, "Write the JSON or CSV to this file (whole, or not at all) instead of standard output");
  c->add_option("--set", args->settings,
                "Change a setting, name=value in metres: voxel_size_m (0.015), alpha_m (0.02), concave_alpha_m "
                "(0.02), layer_thickness_m (0.02), concave_grid_m (0.002), alpha_grid_m (0.004)");
  c->add_option("--columns", args->columns, "Column spec of a text cloud, e.g. x,y,z,r,g,b or x,y,z,_,intensity");
  c->add_flag("--refuse-nan", args->refuse_non_finite, "Fail on NaN or infinite coordinates instead of dropping them");
  c->add_option("--preset", args->preset,
                "soybean: the paper's preprocessing first (reference object removed by HSV deviation 0.2, vegetation "
                "kept by excess green > 0.05, SOR k 20 / 3 sigma, points 1 cm below the pot rim z = 0 dropped)")
      ->check(CLI::IsMember({"soybean"}));
  c->add_option("--reference-size", args->reference_size_m,
                "With --preset soybean: the reference object's size in metres, to scale a cloud that is not metric yet");
  AddBootstrapOptions(c, args->bootstrap, "parameter", "json: \"uncertainty\"; csv: KEY_sd columns");
  c->footer("Parameters (the soybean rig paper's table; SI units):\n" + traits::CanopyDefinitions() +
            "\nThe side projections are taken along the top view's principal axis (side) and across it (side_yz)."
            "\nConcave hulls and the alpha shape take alpha as a radius in metres.");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace phenorig::app
