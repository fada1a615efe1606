// Plant instances in a plot: phenorig's `plants-in-plot` steps against PCL 1.13's Euclidean
// cluster extraction (the peer for the Euclidean baseline, the one classical method both have)
// on the same plant-synth field in the same run, with each method's F-score and IoU against the
// field's own labels. The field: rows of cotton V6 at the cotton paper's density (0.66 m rows,
// 10 cm in the row), 45 plants by default, about 1.2M points. Prints wall times, per-plant trait
// time and peak memory. Usage: bench_instances [plants] [plant-spacing-m].
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "plant-synth/field.hpp"
#include "traits/field/cloth_ground.hpp"
#include "traits/field/instance_baselines.hpp"
#include "traits/field/instance_evaluation.hpp"
#include "traits/field/instance_traits.hpp"
#include "traits/field/plant_instances.hpp"

namespace {

using namespace phenorig::traits;
namespace synth = phenorig::synth;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double PeakMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024;
}

void Row(const char* name, double seconds, const InstanceScores& s) {
  std::printf("| %s | %.2f | %zu | %zu | %zu | %zu | %.3f | %.3f |\n", name, seconds, s.predicted, s.tp, s.fp, s.fn, s.f_score, s.iou);
}

}  // namespace

int main(int argc, char** argv) {
  const int plants = argc > 1 ? std::atoi(argv[1]) : 45;
  synth::FieldSpec spec;
  spec.rows = 3;
  spec.plants_per_row = (plants + 2) / 3;
  spec.plant_spacing_m = argc > 2 ? std::atof(argv[2]) : 0.10;
  auto field = synth::GenerateField(spec);
  if (!field) return std::fprintf(stderr, "%s\n", field.error().message.c_str()), 1;
  const Cloud cloud = synth::SampleField(*field, {});
  std::vector<int> truth;
  for (float v : cloud.scalars.at("instance")) truth.push_back(static_cast<int>(v));
  std::printf("field: %zu plants, %zu points, %.2f m plant spacing\n\n", field->truth.size(), cloud.size(), spec.plant_spacing_m);

  // plants-in-plot's first step; this clean field has no strays, so the steps below run on all of it.
  auto t0 = Clock::now();
  const std::vector<bool> inlier = PlotInliers(cloud);
  std::printf("outliers (local density, k 20): %zu points, %.2f s\n", static_cast<size_t>(std::count(inlier.begin(), inlier.end(), false)), Since(t0));
  t0 = Clock::now();
  const GroundResult ground = *ClothGround(cloud, InstanceGroundOptions(true));
  const double ground_s = Since(t0);
  std::printf("ground (HCSF, 5 cm cloth): %.2f s\n\n", ground_s);
  std::printf("| method | s | instances | TP | FP | FN | F | IoU |\n|---|---|---|---|---|---|---|---|\n");

  InstanceSegmentation ours;
  for (InstanceMethod method : {InstanceMethod::kAttachment, InstanceMethod::kRegionGrowing}) {
    InstanceOptions options;
    options.method = method;
    t0 = Clock::now();
    InstanceSegmentation s = *SegmentPlantInstances(cloud, ground, options);
    const double seconds = Since(t0);
    Row(method == InstanceMethod::kAttachment ? "phenorig attachment" : "phenorig region growing (Liu et al.)", seconds,
        ScoreInstances(truth, s.instance_of_point));
    if (method == InstanceMethod::kAttachment) ours = std::move(s);
  }
  for (const BaselineResult& b : RunInstanceBaselines(cloud, ground.ground)) {
    const std::string name = "phenorig " + b.name;
    Row(name.c_str(), b.seconds, ScoreInstances(truth, b.instance_of_point));
  }
  // PCL's Euclidean clustering on the same plant points, 1.5 cm, clusters of 100 points or more.
  {
    pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
    std::vector<uint32_t> index;
    for (uint32_t i = 0; i < cloud.size(); ++i)
      if (!ground.ground[i]) points->push_back({cloud.xyz[i].x(), cloud.xyz[i].y(), cloud.xyz[i].z()}), index.push_back(i);
    t0 = Clock::now();
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(points);
    std::vector<pcl::PointIndices> clusters;
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(0.015);
    ec.setMinClusterSize(100);
    ec.setMaxClusterSize(100000000);
    ec.setSearchMethod(tree);
    ec.setInputCloud(points);
    ec.extract(clusters);
    const double seconds = Since(t0);
    std::vector<int> labels(cloud.size(), -1);
    for (size_t c = 0; c < clusters.size(); ++c)
      for (int i : clusters[c].indices) labels[index[static_cast<size_t>(i)]] = static_cast<int>(c);
    Row("PCL EuclideanClusterExtraction", seconds, ScoreInstances(truth, labels));
  }

  std::vector<std::vector<uint32_t>> members(ours.plants.size());
  for (uint32_t i = 0; i < cloud.size(); ++i)
    if (ours.instance_of_point[i] >= 0) members[static_cast<size_t>(ours.instance_of_point[i])].push_back(i);
  t0 = Clock::now();
  for (size_t k = 0; k < ours.plants.size(); ++k)
    MeasureFieldPlant(cloud, members[k], ground.height_above_ground_m, ours.leaf_of_point, ours.plants[k], static_cast<int>(k), "cotton");
  const double traits_s = Since(t0);
  std::printf("\nper-plant traits (height, organs: cotyledon node, leaves and their meshed areas): %.3f s a plant (%zu plants)\n",
              traits_s / static_cast<double>(std::max<size_t>(1, ours.plants.size())), ours.plants.size());
  std::printf("peak memory: %.0f MB\n", PeakMb());
  return 0;
}
