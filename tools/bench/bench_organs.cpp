// One method's organs of one labelled plant cloud (plant-synth's plant.ply), as one line of JSON:
// seconds, leaves found, and the leaf-instance F-score against the cloud's own labels. Run per
// method by bench_organs.sh, whole process each, so that /usr/bin/time gives each its peak memory.
//
//   bench_organs phenorig|octree-baseline|pcl-region-growing CLOUD [SPECIES]
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "traits/io/cloud_io.hpp"
#include "traits/organs/octree_baseline.hpp"
#include "traits/organs/organ_evaluation.hpp"
#include "traits/organs/organ_segmentation.hpp"
#include "traits/organs/organ_traits.hpp"

using namespace phenorig::traits;

namespace {

// PCL's region growing on normals and curvature (its tutorial's settings scaled to plants:
// 30 neighbours, 3.5 degrees smoothness, curvature 1.0), every region a leaf candidate.
LabelledPoints PclRegionGrowing(const Cloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : cloud.xyz) points->push_back({p.x(), p.y(), p.z()});
  pcl::search::Search<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setSearchMethod(tree);
  ne.setInputCloud(points);
  ne.setKSearch(30);
  ne.compute(*normals);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setMinClusterSize(50);
  rg.setSearchMethod(tree);
  rg.setNumberOfNeighbours(30);
  rg.setInputCloud(points);
  rg.setInputNormals(normals);
  rg.setSmoothnessThreshold(3.5f / 180.0f * static_cast<float>(M_PI));
  rg.setCurvatureThreshold(1.0f);
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  LabelledPoints out{cloud.xyz, std::vector<int>(cloud.size(), static_cast<int>(OrganClass::kOther)), std::vector<int>(cloud.size(), -1)};
  for (size_t c = 0; c < clusters.size(); ++c)
    for (int i : clusters[c].indices) out.organ[i] = static_cast<int>(OrganClass::kLeaf), out.instance[i] = static_cast<int>(c);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_organs phenorig|octree-baseline|pcl-region-growing CLOUD [SPECIES]\n";
    return 2;
  }
  const std::string method = argv[1];
  auto cloud = ReadCloud(argv[2]);
  if (!cloud) {
    std::cerr << cloud.error().message << "\n";
    return 1;
  }
  LabelledPoints truth{cloud->xyz, {}, {}};
  for (float v : cloud->scalars.at("organ")) truth.organ.push_back(static_cast<int>(v));
  for (float v : cloud->scalars.at("instance")) truth.instance.push_back(static_cast<int>(v));
  const auto start = std::chrono::steady_clock::now();
  LabelledPoints predicted;
  int leaves = 0;
  if (method == "phenorig") {
    auto seg = SegmentOrgans(*cloud, OrganOptionsFor(argc > 3 ? argv[3] : "generic"));
    if (!seg) return 1;
    leaves = MeasureOrganTraits(*cloud, *seg).plant.leaf_count;  // every per-leaf trait
    predicted = {cloud->xyz, seg->organ_of_point, seg->instance_of_point};
  } else if (method == "octree-baseline") {
    predicted = OctreeBaseline(*cloud);
  } else if (method == "pcl-region-growing") {
    predicted = PclRegionGrowing(*cloud);
  } else {
    std::cerr << "unknown method " << method << "\n";
    return 2;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const OrganEvaluation e = EvaluateOrgans(predicted, truth);
  if (method != "phenorig") leaves = e.instances.predicted;
  std::printf("{\"method\": \"%s\", \"points\": %zu, \"seconds\": %.3f, \"leaves\": %d, \"truth_leaves\": %d, \"f_score\": %.3f}\n",
              method.c_str(), cloud->size(), seconds, leaves, e.instances.truth, e.instances.f_score);
  return 0;
}
