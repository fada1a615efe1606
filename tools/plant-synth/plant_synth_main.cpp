// plant-synth: a synthetic plant with its ground truth, as a mesh, a sampled cloud and JSON.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "field_command.hpp"
#include "growth_options.hpp"
#include "ground_truth.hpp"
#include "mesh_distance.hpp"
#include "plant.hpp"
#include "sample.hpp"
#include "traits/io/cloud_io.hpp"

int main(int argc, char** argv) {
  using namespace phenorig::synth;
  PlantSpec spec;
  SampleOptions sample;
  std::string out;
  CLI::App app{"Synthetic plants with ground truth: a labelled mesh, a sampled cloud, ground_truth.json"};
  app.add_option("--species", spec.species, "soybean, cotton, wheat, maize, sorghum or brassica (a rosette with a flowering stem)")->capture_default_str();
  app.add_option("--stage", spec.stage, "V1..V12 (leaf nodes); R1..R6 for soybean and brassica")->capture_default_str();
  app.add_option("--seed", spec.seed, "Every random choice follows from it")->capture_default_str();
  app.add_option("--setting", spec.setting, "table (pot on a table) or soil")->capture_default_str();
  AddGrowthLawOptions(app, spec.growth);
  bool no_reference = false;
  app.add_flag("--no-reference", no_reference, "Leave out the reference sphere");
  app.add_option("--density", sample.density_per_m2, "Cloud points per square metre of surface")->capture_default_str();
  app.add_option("--noise", sample.noise_m, "Gaussian noise per axis, metres")->capture_default_str();
  app.add_option("--outliers", sample.outlier_fraction, "Extra uniform outliers, as a fraction of the points")->capture_default_str();
  app.add_option("--holes", sample.holes, "Occlusion holes (emptied spheres)")->capture_default_str();
  app.add_option("--hole-radius", sample.hole_radius_m, "Their radius, metres")->capture_default_str();
  app.add_option("--out", out, "Folder for mesh.ply, scene_mesh.ply, plant.ply, scene.ply, ground_truth.json");
  std::string measured;
  app.add_option("--distance-of", measured,
                 "Instead of writing the plant: how far this cloud (a reconstruction of it) lies from its mesh, as "
                 "JSON (points, median_m, p95_m, max_m, normal_median_deg)");
  app.footer("plant.ply holds the plant alone (for the trait engine); scene.ply adds pot, table or soil and the\n"
             "reference object. Every cloud carries per-point 'organ' and 'instance' fields and colours.");
  const auto field_command = AddFieldCommand(app);
  CLI11_PARSE(app, argc, argv);
  if (const int status = field_command(); status >= 0) return status;
  spec.reference = !no_reference;
  sample.seed = spec.seed;

  auto plant = GeneratePlant(spec);
  if (!plant) {
    std::cerr << "plant-synth: " << plant.error().message << "\n";
    return 2;
  }
  if (!measured.empty()) {
    auto cloud = phenorig::traits::ReadCloud(measured);
    if (!cloud) {
      std::cerr << "plant-synth: " << cloud.error().message << "\n";
      return 2;
    }
    const DistanceSummary d = SummariseDistances(MeshDistance(plant->plant), cloud->xyz, cloud->normals);
    std::cout << nlohmann::ordered_json{{"points", d.points}, {"median_m", d.median_m}, {"p95_m", d.p95_m},
                                        {"max_m", d.max_m}, {"normal_median_deg", d.normal_median_deg}}.dump() << "\n";
    return 0;
  }
  if (out.empty()) {
    std::cerr << "plant-synth: --out FOLDER is needed (or --distance-of CLOUD)\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::cerr << "plant-synth: cannot create " << out << ": " << ec.message() << "\n";
    return 1;
  }
  Mesh scene = plant->plant;
  scene.Append(plant->scene);
  if (!WriteMeshPly(out + "/mesh.ply", plant->plant) || !WriteMeshPly(out + "/scene_mesh.ply", scene)) {
    std::cerr << "plant-synth: cannot write the meshes into " << out << "\n";
    return 1;
  }
  for (const auto& [name, mesh] : {std::pair<std::string, const Mesh*>{"plant.ply", &plant->plant}, {"scene.ply", &scene}})
    if (auto ok = phenorig::traits::WritePly(out + "/" + name, SampleMesh(*mesh, sample)); !ok) {
      std::cerr << "plant-synth: " << ok.error().message << "\n";
      return 1;
    }
  std::ofstream(out + "/ground_truth.json") << GroundTruth(*plant).dump(2) << "\n";
  std::cout << "plant-synth: " << spec.species << " " << spec.stage << " seed " << spec.seed << ": "
            << plant->leaves.size() << " leaves, " << plant->plant.faces.size() << " plant faces -> " << out << "\n";
  return 0;
}
