#include "traits_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "traits/io/cloud_io.hpp"
#include "traits/measure/canopy_parameters.hpp"

namespace phenorig::app {

namespace {

struct TraitsArgs {
  std::string cloud;
  std::string format = "json";
  std::vector<std::string> settings;
  std::string columns;
  bool refuse_non_finite = false;
};

int Fail(const std::string& message) {
  std::cerr << "phenorig traits: " << message << "\n";
  return 1;
}

int Run(const TraitsArgs& a) {
  traits::CanopyOptions options;
  for (const std::string& s : a.settings) {
    const auto eq = s.find('=');
    double value = 0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument(s);
      size_t used = 0;
      value = std::stod(s.substr(eq + 1), &used);
      if (used != s.size() - eq - 1) throw std::invalid_argument(s);
    } catch (const std::exception&) {
      std::cerr << "phenorig traits: --set '" << s << "': expected name=number, e.g. voxel_size_m=0.01\n";
      return 2;
    }
    if (auto ok = options.Set(s.substr(0, eq), value); !ok) {
      std::cerr << "phenorig traits: --set: " << ok.error().message << "\n";
      return 2;
    }
  }
  traits::ReadReport report;
  auto cloud = traits::ReadCloud(a.cloud, {.drop_non_finite = !a.refuse_non_finite, .columns = a.columns}, &report);
  if (!cloud) return Fail(cloud.error().message);
  if (report.non_finite_dropped > 0)
    std::cerr << "phenorig traits: dropped " << report.non_finite_dropped << " points with NaN or infinite coordinates\n";
  auto measured = traits::MeasureCanopy(*cloud, options);
  if (!measured) return Fail(a.cloud + ": " + measured.error().message);

  if (a.format == "csv") {
    std::string header = "input,points", row = a.cloud + "," + std::to_string(cloud->size());
    for (const auto& t : *measured) {
      header += "," + t.key;
      char value[32];
      std::snprintf(value, sizeof value, "%.9g", t.value);
      row += std::string(",") + value;
    }
    for (const auto& [name, value] : options.Echo()) {
      header += ",param_" + name;
      row += "," + std::to_string(value);
    }
    std::cout << header << "\n" << row << "\n";
    return 0;
  }
  nlohmann::ordered_json j;
  j["input"] = a.cloud;
  j["points"] = cloud->size();
  j["non_finite_dropped"] = report.non_finite_dropped;
  nlohmann::ordered_json units;
  for (const auto& t : *measured) {
    j[t.key] = t.value;
    units[t.key] = t.unit;
  }
  j["units"] = units;
  nlohmann::ordered_json params;
  for (const auto& [name, value] : options.Echo()) params[name] = value;
  j["parameters"] = params;
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

void AddTraitsCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TraitsArgs>();
  CLI::App* c = app.add_subcommand("traits", "Canopy parameters of one plant cloud (metric, levelled, z up, base at z = 0)");
  c->add_option("cloud", args->cloud, "Point cloud: .ply, .pcd, .xyz, .csv or .txt")->required();
  c->add_option("--format", args->format, "Output format")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  c->add_option("--set", args->settings,
                "Change a setting, name=value in metres: voxel_size_m (0.015), alpha_m (0.02), concave_alpha_m "
                "(0.02), layer_thickness_m (0.02), concave_grid_m (0.002), alpha_grid_m (0.004)");
  c->add_option("--columns", args->columns, "Column spec of a text cloud, e.g. x,y,z,r,g,b or x,y,z,_,intensity");
  c->add_flag("--refuse-nan", args->refuse_non_finite, "Fail on NaN or infinite coordinates instead of dropping them");
  c->footer("Parameters (the soybean rig paper's table; SI units):\n" + traits::CanopyDefinitions() +
            "\nThe side projections are taken along the top view's principal axis (side) and across it (side_yz)."
            "\nConcave hulls and the alpha shape take alpha as a radius in metres.");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace phenorig::app
