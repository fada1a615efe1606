#include "field_commands.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "traits/field/roughness.hpp"
#include "traits/filter/morton.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::app {

namespace {

struct RoughnessArgs {
  std::string in, out, columns, format = "json";
  double radius = 0.10;
};

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int RunRoughness(const RoughnessArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig roughness: " << m << "\n";
    return 1;
  };
  const auto t0 = std::chrono::steady_clock::now();
  traits::ReadReport report;
  auto cloud = traits::ReadCloud(a.in, {.columns = a.columns}, &report);
  if (!cloud) return fail(cloud.error().message);
  if (const std::string dropped = traits::DroppedSummary(report); !dropped.empty()) std::cerr << a.in << ": " << dropped << "\n";
  std::fprintf(stderr, "read %zu points of %s in %.2f s\n", cloud->size(), a.in.c_str(), Since(t0));
  // Morton order first: neighbour searches run several times faster on a coherent cloud.
  traits::SortMorton(*cloud);
  const auto t1 = std::chrono::steady_clock::now();
  auto roughness = traits::PointRoughness(*cloud, {.radius_m = a.radius});
  if (!roughness) return fail(roughness.error().message);
  std::fprintf(stderr, "point roughness of %zu points (radius %.3f m) in %.2f s\n", cloud->size(), a.radius, Since(t1));
  auto cr = traits::CanopyRoughnessOf(*roughness);
  if (!cr) return fail(a.in + ": " + cr.error().message);
  if (cr->without_plane > cloud->size() / 10)
    std::cerr << "phenorig roughness: warning: " << cr->without_plane << " of " << cloud->size()
              << " points have fewer than 3 neighbours within " << a.radius << " m and no roughness: the cloud is sparse for the radius\n";
  if (!a.out.empty()) {
    cloud->scalars["point_roughness"] = std::move(*roughness);
    if (auto ok = traits::WriteCloud(a.out, *cloud); !ok) return fail(ok.error().message);
  }
  nlohmann::ordered_json j = {{"cloud", a.in},
                              {"radius_m", a.radius},
                              {"points", cloud->size()},
                              {"points_without_plane", cr->without_plane},
                              {"canopy_roughness", cr->canopy_roughness},
                              {"point_roughness_median_m", cr->median_m},
                              {"point_roughness_iqr_m", cr->iqr_m},
                              {"point_roughness_q1_m", cr->q1_m},
                              {"point_roughness_q3_m", cr->q3_m}};
  if (a.format == "csv") {
    std::string header, row;
    for (const auto& [key, value] : j.items()) {
      header += (header.empty() ? "" : ",") + key;
      row += (row.empty() ? "" : ",") + (value.is_string() ? value.get<std::string>() : value.dump());
    }
    std::cout << header << "\n" << row << "\n";
  } else {
    std::cout << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

void AddFieldCommands(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<RoughnessArgs>();
  CLI::App* c = app.add_subcommand(
      "roughness",
      "Canopy roughness of a plot's cloud (Herrero-Huerta et al. 2020): each point's distance to the least-squares plane of its "
      "neighbours within a sphere, the point left out (CloudCompare's ROUGH), and CR = IQR^median of those distances in metres");
  c->add_option("cloud", a->in, "The plot's cloud, in metres (.ply, .pcd, .las, .xyz, .csv, .txt)")->required();
  c->add_option("--radius", a->radius, "The sphere's radius in metres (the paper: 0.10)")->capture_default_str();
  c->add_option("--out", a->out, "Write the cloud with a point_roughness field (metres; NaN without 3 neighbours) here");
  c->add_option("--columns", a->columns, "Column spec of a text input, e.g. x,y,z,r,g,b");
  c->add_option("--format", a->format, "json or csv")->check(CLI::IsMember({"json", "csv"}))->capture_default_str();
  c->callback([a, exit_code] { *exit_code = RunRoughness(*a); });
}

}  // namespace phenorig::app
