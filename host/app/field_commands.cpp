#include "field_commands.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "traits/field/cloth_ground.hpp"
#include "traits/field/regularise.hpp"
#include "traits/field/roughness.hpp"
#include "traits/filter/morton.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::app {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

struct RoughnessArgs {
  std::string in, out, columns, format = "json";
  double radius = 0.10;
};


struct GroundArgs {
  std::string in, out, model, columns;
  traits::ClothOptions cloth;
  std::vector<double> vegetation_hue = {60, 180};
};

int RunGround(const GroundArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig ground: " << m << "\n";
    return 1;
  };
  auto cloud = ReadFieldCloud(a.in, a.columns);
  if (!cloud) return fail(cloud.error().message);
  const auto t1 = std::chrono::steady_clock::now();
  traits::ClothOptions cloth = a.cloth;
  cloth.vegetation_hue_min_deg = a.vegetation_hue[0], cloth.vegetation_hue_max_deg = a.vegetation_hue[1];
  auto ground = traits::ClothGround(*cloud, cloth);
  if (!ground) return fail(a.in + ": " + ground.error().message);
  std::fprintf(stderr, "cloth of %d x %d particles settled in %d steps, %.2f s\n", ground->model.columns, ground->model.rows,
               ground->iterations, Since(t1));
  // LAS's classes: 2 ground; a point the input called ground that is not becomes 1 (unclassified).
  std::vector<float>& classes = cloud->scalars["classification"];
  classes.resize(cloud->size(), 1);
  std::vector<float> flag(cloud->size());
  for (size_t i = 0; i < cloud->size(); ++i) {
    flag[i] = ground->ground[i];
    if (ground->ground[i]) classes[i] = 2;
    else if (classes[i] == 2 || classes[i] == 0) classes[i] = 1;
  }
  cloud->scalars["ground"] = std::move(flag);
  cloud->scalars["height_above_ground_m"] = ground->height_above_ground_m;
  if (auto ok = traits::WriteCloud(a.out, *cloud, {{"ground", "classification"}, {}}); !ok) return fail(ok.error().message);
  if (!a.model.empty()) {
    traits::Cloud grid;  // the ground model as points, one per cloth particle, in world coordinates
    grid.crs = cloud->crs;
    const traits::GroundModel& m = ground->model;
    grid.origin = Eigen::Vector3d(m.corner.x(), m.corner.y(), cloud->origin.z());
    for (int r = 0; r < m.rows; ++r)
      for (int c = 0; c < m.columns; ++c)
        grid.xyz.emplace_back(static_cast<float>(c * m.step_m), static_cast<float>(r * m.step_m),
                              static_cast<float>(m.z[static_cast<size_t>(r) * m.columns + c] - cloud->origin.z()));
    if (auto ok = traits::WriteCloud(a.model, grid); !ok) return fail(ok.error().message);
  }
  const nlohmann::ordered_json j = {{"cloud", a.in},
                                    {"points", cloud->size()},
                                    {"ground_points", ground->ground_points},
                                    {"ground_fraction", static_cast<double>(ground->ground_points) / cloud->size()},
                                    {"iterations", ground->iterations},
                                    {"cloth", {{"resolution_m", a.cloth.resolution_m},
                                               {"rigidness", a.cloth.rigidness},
                                               {"time_step", a.cloth.time_step},
                                               {"class_threshold_m", a.cloth.class_threshold_m},
                                               {"slope_smoothing", a.cloth.slope_smoothing},
                                               {"hue", a.cloth.hue},
                                               {"columns", ground->model.columns},
                                               {"rows", ground->model.rows}}},
                                    {"out", a.out}};
  std::cout << j.dump(2) << "\n";
  return 0;
}

int RunRoughness(const RoughnessArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig roughness: " << m << "\n";
    return 1;
  };
  auto cloud = ReadFieldCloud(a.in, a.columns);
  if (!cloud) return fail(cloud.error().message);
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

struct RegulariseArgs {
  std::string in, out, columns;
  traits::RegulariseOptions options;
};

int RunRegularise(const RegulariseArgs& a) {
  auto fail = [](const std::string& m) {
    std::cerr << "phenorig regularise: " << m << "\n";
    return 1;
  };
  auto cloud = ReadFieldCloud(a.in, a.columns);
  if (!cloud) return fail(cloud.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  traits::RegulariseReport r;
  auto regular = traits::Regularise(*cloud, a.options, &r);
  if (!regular) return fail(a.in + ": " + regular.error().message);
  std::fprintf(stderr, "regularised in %.2f s\n", Since(t0));
  if (auto ok = traits::WriteCloud(a.out, *regular); !ok) return fail(ok.error().message);
  const nlohmann::ordered_json j = {{"cloud", a.in}, {"points", cloud->size()}, {"surface_points", r.surface_points},
                                    {"triangles", r.triangles}, {"repair_triangles", r.repair_triangles},
                                    {"smoothed_vertices", r.smoothed_vertices}, {"mesh_area_m2", r.mesh_area_m2},
                                    {"sampled", r.sampled}, {"kept", r.kept}, {"out", a.out}};
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace

Result<traits::Cloud> ReadFieldCloud(const std::string& path, const std::string& columns) {
  const auto t0 = std::chrono::steady_clock::now();
  traits::ReadReport report;
  auto cloud = traits::ReadCloud(path, {.columns = columns}, &report);
  if (!cloud) return cloud;
  if (const std::string dropped = traits::DroppedSummary(report); !dropped.empty()) std::cerr << path << ": " << dropped << "\n";
  std::fprintf(stderr, "read %zu points of %s in %.2f s\n", cloud->size(), path.c_str(), Since(t0));
  return cloud;
}

void AddFieldCommands(CLI::App& app, int* exit_code) {
  auto g = std::make_shared<GroundArgs>();
  CLI::App* ground = app.add_subcommand(
      "ground", "Ground of a field cloud by cloth simulation (Zhang et al. 2016): writes the cloud with ground (1/0), "
                "classification (2 ground) and height_above_ground_m fields, heights above the local ground");
  ground->add_option("cloud", g->in, "The field cloud (.ply, .pcd, .las, .xyz, .csv, .txt)")->required();
  ground->add_option("--out", g->out, "The labelled cloud (.ply, .las, .csv)")->required();
  ground->add_option("--model", g->model, "Write the ground model (the settled cloth, a point per particle) here");
  ground->add_option("--resolution", g->cloth.resolution_m, "Cloth grid step in metres (about the ground's point spacing)")
      ->capture_default_str();
  ground->add_option("--rigidness", g->cloth.rigidness, "1 steep slopes, 2 relief, 3 flat")->capture_default_str();
  ground->add_option("--time-step", g->cloth.time_step, "Of the cloth's fall")->capture_default_str();
  ground->add_option("--iterations", g->cloth.iterations, "Steps at most")->capture_default_str();
  ground->add_option("--class-threshold", g->cloth.class_threshold_m, "A point this close to the cloth (m) is ground")
      ->capture_default_str();
  ground->add_flag("--slope-smoothing", g->cloth.slope_smoothing, "Lower cloth left hanging over steep, bare ground onto it");
  ground->add_flag("--hue", g->cloth.hue, "HCSF (Liu et al. 2026): points of vegetation's hue (HSI) neither stop the cloth nor are ground");
  ground->add_option("--vegetation-hue", g->vegetation_hue, "With --hue: vegetation's hue range in degrees, MIN,MAX")
      ->delimiter(',')->expected(2)->capture_default_str();
  ground->add_option("--columns", g->columns, "Column spec of a text input, e.g. x,y,z,r,g,b");
  ground->callback([g, exit_code] { *exit_code = RunGround(*g); });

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

  auto r = std::make_shared<RegulariseArgs>();
  CLI::App* reg = app.add_subcommand(
      "regularise",
      "Regularise a field cloud's point density (Herrero-Huerta et al. 2020): the top surface meshed (Delaunay in x, y), "
      "holes closed by the triangulation and smoothed around, points sampled on the mesh at a fixed density, then "
      "Poisson-disk thinning");
  reg->add_option("cloud", r->in, "The field cloud (.las, .ply, .pcd, .xyz, .csv)")->required();
  reg->add_option("out", r->out, "The regularised cloud (.las, .ply, .csv); colours kept, other fields not")->required();
  reg->add_option("--density", r->options.density_per_m2, "Points sampled per square metre of the mesh")->capture_default_str();
  reg->add_option("--min-distance", r->options.min_distance_m, "Poisson-disk radius, metres")->capture_default_str();
  reg->add_option("--surface-cell", r->options.surface_cell_m, "The top surface: the highest point of each column this wide, metres")
      ->capture_default_str();
  reg->add_option("--max-edge", r->options.max_edge_m, "Triangles with a longer edge (m) are no surface: voids stay open")->capture_default_str();
  reg->add_option("--hole-edge", r->options.hole_edge_m, "Triangles with a longer edge (m) repair a hole")->capture_default_str();
  reg->add_option("--smoothing-radius", r->options.smoothing_radius_m, "Vertices this near a repair (m) are smoothed")->capture_default_str();
  reg->add_option("--seed", r->options.seed, "Of the sampling and the thinning")->capture_default_str();
  reg->add_option("--columns", r->columns, "Column spec of a text input, e.g. x,y,z,r,g,b");
  reg->callback([r, exit_code] { *exit_code = RunRegularise(*r); });
}

}  // namespace phenorig::app
