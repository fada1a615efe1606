// Plants in a row or plot, one instance each, by the geometry-aware dynamic constraint of Liu et
// al. (2026), "PhenotypeAI: 3D Gaussian splatting and geometry-aware instance segmentation of
// field cotton populations": every step of theirs, on a ground-classified cloud.
//  1. Localisation: the points in a height layer [L_l, L_h] above the ground, where only stems
//     stand, clustered by DBSCAN; each cluster's mean x, y is a plant's localisation point.
//  2. Constraint: R_h, the highest point within a cylinder of radius d about it, and the
//     plant's constraint volume, the vertical cylinder of radius R_h tan(alpha) above the ground.
//  3. Region growing from the localisation cluster: to a neighbour q of p when |p - q| < delta,
//     their normals agree (|cos| >= tau_N) and q is inside the plant's constraint.
//  4. Overlap correction: a point several plants grew into goes to the plant whose own points
//     about it (within R_loc, normals agreeing) fit a RANSAC plane within gamma_2 of it and
//     whose curvature it matches within gamma_1 standard deviations.
// Three choices of ours, where the paper is silent: growth runs on a voxel grid of the cloud
// (labels go back to every point through its voxel); a voxel whose neighbourhood is a line (a
// stem or petiole thinner than delta) has no normal, so growth along it goes by distance alone;
// and points no test settles (claimed by several plants and fitting none or several, or reached
// by none though inside a constraint) go to the plant nearest along the cloud, a shortest-path
// competition in which steps across differing normals cost more.
#pragma once
#include <Eigen/Core>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cloth_ground.hpp"
#include "traits/cloud.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

enum class InstanceMethod {
  kAttachment,     // ours: leaves go to the plant whose petiole or stem enters them (leaf_attachment.hpp)
  kRegionGrowing,  // Liu et al.'s steps 3 and 4, as written
};

struct InstanceOptions {
  InstanceMethod method = InstanceMethod::kAttachment;
  double layer_low_m = 0.01;       // L_l: the localisation layer above the ground (below the lowest leaves)
  double layer_high_m = 0.025;     // L_h
  double eps_m = 0.012;            // DBSCAN radius in the layer (0: from the data, the paper's formula)
  int min_points = 6;              // DBSCAN MinPts
  int min_stem_points = 10;        // a layer cluster smaller than this is noise, not a stem
  double cylinder_radius_m = 0.03; // d
  double cone_angle_deg = 35;      // alpha
  double growth_distance_m = 0.015;  // delta
  double normal_cos = 0.85;        // tau_N
  double overlap_radius_m = 0.02;  // R_loc
  double curvature_sd = 2.0;       // gamma_1
  double plane_distance_m = 0.004; // gamma_2
  double voxel_m = 0.004;          // the growth grid; 0 grows on the points themselves

  Result<void> Set(const std::string& name, double value);
  Result<void> Check() const;
  std::vector<std::pair<std::string, double>> Echo() const;  // name (with its unit suffix), value
};

// The species' settings: grasses' leaves arch out well beyond the cotton paper's 35-degree cone
// (a wheat leaf reaches about as far as the plant is tall, a maize leaf further), so wheat's
// constraint opens at 60 degrees and maize's and sorghum's at 70; any other species: the defaults.
InstanceOptions InstanceOptionsFor(const std::string& species);

struct PlantInstance {
  Eigen::Vector2d location{0, 0};  // cloud x, y of its localisation point
  double ground_z = 0;             // the ground's cloud z beneath it
  double region_height_m = 0;      // R_h, above the ground
  double constraint_radius_m = 0;  // R_h tan(alpha)
  size_t points = 0;
  // Whether cloud position c is inside the plant's constraint (the cylinder above the ground).
  bool Holds(const Eigen::Vector3f& c) const {
    return (c.head<2>().cast<double>() - location).squaredNorm() <= constraint_radius_m * constraint_radius_m;
  }
};

struct InstanceSegmentation {
  std::vector<int> instance_of_point;  // -1: ground, or a point no plant took
  std::vector<int> leaf_of_point;      // the attachment method's leaves (ids shared by no two); -1 elsewhere
  std::vector<PlantInstance> plants;
  size_t claimed_by_several = 0;   // voxels after growth
  size_t settled_by_plane = 0;     // of those, settled by the overlap test
  size_t settled_by_path = 0;      // voxels settled by the shortest-path competition
  size_t surfaces = 0, surfaces_attached = 0, surfaces_continued = 0, surfaces_shared = 0;  // the attachment method's
  std::vector<std::string> notes;  // what makes the result doubtful
};

// cloud: the plot; ground: 1 per ground point; height: each point above the ground; ground_z:
// the ground's z (cloud coordinates) at a cloud x, y.
Result<InstanceSegmentation> SegmentPlantInstances(const Cloud& cloud, const std::vector<uint8_t>& ground,
                                                   const std::vector<float>& height,
                                                   const std::function<double(double, double)>& ground_z,
                                                   const InstanceOptions& options = {});
// The same above the ground the cloth found for this cloud (its model gives ground_z).
Result<InstanceSegmentation> SegmentPlantInstances(const Cloud& cloud, const GroundResult& ground, const InstanceOptions& options = {});

// Liu et al.'s first step, before the ground: outlier removal. Stray points in the air would
// otherwise stand as plants of their own or join leaves, and those under the soil pull the cloth
// down. The paper's statistical removal, with a global threshold, also cuts the thin stems the
// plants are found by (2 SD took 3 % of a clean synthetic row, and its F-score from 0.87 to
// 0.08), so the threshold here is local (LocalDensityOutliers): a point whose mean distance to
// its k neighbours exceeds `ratio` times theirs, or whose nearest neighbour is `global_ratio` times
// farther than the plot's median. k = 0
// keeps every point. Returns the keep mask.
struct PlotOutlierOptions {
  int k = 20;
  double ratio = 3.0;  // 2 took petiole points of a sparse synthetic row (50,000 points/m^2); 3 took none
  double global_ratio = 6.0;
};
std::vector<bool> PlotInliers(const Cloud& cloud, const PlotOutlierOptions& options = {});

// The whole of it on a plot as read: outliers, the ground (cloth's hue on where `cloth` asks and
// the cloud has colours), the instances; each step's seconds for progress lines.
struct PlotInstances {
  std::vector<bool> inlier;        // per input point
  std::vector<uint32_t> input_index;  // plot point k is input point input_index[k]
  Cloud plot;                      // the inliers, which the ground and instances are of
  GroundResult ground;
  InstanceSegmentation instances;
  double outlier_s = 0, ground_s = 0, instance_s = 0;
};
Result<PlotInstances> FindPlantInstances(const Cloud& cloud, const ClothOptions& cloth, const InstanceOptions& options = {},
                                         const PlotOutlierOptions& outliers = {});

// The ground plants are found above: a cloth of 5 cm (a few soil points' spacing) and a class
// threshold of 8 mm, under the 1-2.5 cm layer their stems are found in; with hue, HCSF.
ClothOptions InstanceGroundOptions(bool hue);

}  // namespace phenorig::traits
