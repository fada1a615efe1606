// One side of the Poisson leaf-mesh benchmark (bench_leaf_mesh.sh): every leaf of a plant-synth
// cloud, taken by its own labels, meshed by phenorig's PoissonLeafMesh; each leaf's points are
// also written to DIR/leaf_<instance>.xyz for the peer. Prints one JSON object per leaf.
//
//   bench_leaf_mesh plant.ply ground_truth.json DIR
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "traits/io/cloud_io.hpp"
#include "traits/organs/organ_classes.hpp"
#include "traits/organs/poisson_leaf_mesh.hpp"

int main(int argc, char** argv) {
  using namespace phenorig::traits;
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_leaf_mesh plant.ply ground_truth.json DIR\n");
    return 2;
  }
  auto cloud = ReadCloud(argv[1]);
  if (!cloud) {
    std::fprintf(stderr, "%s\n", cloud.error().message.c_str());
    return 1;
  }
  std::ifstream truth_file(argv[2]);
  const nlohmann::json truth = nlohmann::json::parse(truth_file);
  std::map<int, std::vector<Eigen::Vector3f>> points_of;
  for (size_t i = 0; i < cloud->size(); ++i)
    if (static_cast<int>(cloud->scalars.at("organ")[i]) == static_cast<int>(OrganClass::kLeaf))
      points_of[static_cast<int>(cloud->scalars.at("instance")[i])].push_back(cloud->xyz[i]);
  for (const auto& leaf : truth["leaves"]) {
    const int id = leaf["instance"];
    const auto& points = points_of[id];
    std::ofstream xyz(std::string(argv[3]) + "/leaf_" + std::to_string(id) + ".xyz");
    for (const auto& p : points) xyz << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    const auto start = std::chrono::steady_clock::now();
    auto mesh = PoissonLeafMesh(points);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s\n", nlohmann::json{{"instance", id},
                                       {"points", points.size()},
                                       {"truth_m2", leaf["area_m2"]},
                                       {"area_m2", mesh ? mesh->area_m2 : 0.0},
                                       {"depth", mesh ? mesh->depth : 0},
                                       {"seconds", seconds}}
                                .dump()
                                .c_str());
  }
  return 0;
}
