// Organ segmentation and leaf traits: analytic plants with known answers, plant-synth's species
// against their ground truth, the evaluation's scores on known mistakes, and bad input.
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "plant-synth/ground_truth.hpp"
#include "plant-synth/plant.hpp"
#include "plant-synth/sample.hpp"
#include "traits/organs/octree_baseline.hpp"
#include "traits/organs/organ_evaluation.hpp"
#include "traits/organs/organ_segmentation.hpp"
#include "traits/organs/segmentation_from_labels.hpp"
#include "rig/rig_file.hpp"
#include "traits/organs/organ_traits.hpp"

namespace phenorig::traits {
namespace {

// Points on a vertical cylinder's side, radius r, from z0 to z1, about 1 mm apart.
void AddStem(Cloud& c, double r, double z0, double z1) {
  const int around = std::max(6, static_cast<int>(2 * M_PI * r / 0.001));
  for (double z = z0; z <= z1; z += 0.001)
    for (int k = 0; k < around; ++k) {
      const double a = 2 * M_PI * k / around;
      c.xyz.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
}

// A flat elliptical blade (pointed at base and tip, as leaves are), length L along azimuth az
// rising at elev, width W, from base, on a 0.5 mm grid.
void AddBlade(Cloud& c, const Eigen::Vector3d& base, double az, double elev, double length, double width) {
  const Eigen::Vector3d along(std::cos(az) * std::cos(elev), std::sin(az) * std::cos(elev), std::sin(elev));
  const Eigen::Vector3d across(-std::sin(az), std::cos(az), 0);
  for (double s = 0; s <= length + 1e-9; s += 0.0005) {
    const double u = 2 * s / length - 1, half = width / 2 * std::sqrt(std::max(0.0, 1 - u * u));
    for (double t = -half; t <= half + 1e-9; t += 0.0005) c.xyz.push_back((base + s * along + t * across).cast<float>());
  }
}

TEST(Organs, StemWithFourBladesHasTheirLengthsWidthsAndAngles) {
  // A 3 mm stem 20 cm tall with four flat elliptical blades leaving it at 4, 8, 12 and 16 cm,
  // alternately, rising at 30 degrees. The midrib is the blade's centre line, so the length is
  // exact but for the tip's last half cell (2 mm nodes) and the stem's radius: 2 mm. The width:
  // the widest tenth of an ellipse is within 1.2 % of its widest, and the 90th percentile over 0.9
  // falls within a 0.5 mm column: 1 mm. The unrolled mesh is an ellipse's area, pi/4 L W, less
  // the alpha shape's loss along its edge: 5 %.
  Cloud c;
  AddStem(c, 0.0015, 0, 0.20);
  const double lengths[] = {0.06, 0.08, 0.10, 0.07}, widths[] = {0.02, 0.03, 0.025, 0.015};
  for (int k = 0; k < 4; ++k)
    AddBlade(c, {0.0015 * std::cos(k * M_PI), 0, 0.04 * (k + 1)}, k * M_PI, M_PI / 6, lengths[k], widths[k]);
  auto seg = SegmentOrgans(c);
  ASSERT_TRUE(seg) << seg.error().message;
  const OrganTraits t = MeasureOrganTraits(c, *seg);
  ASSERT_EQ(t.plant.leaf_count, 4);
  EXPECT_EQ(t.plant.tiller_count, 1);
  EXPECT_NEAR(t.plant.stem_height_m, 0.20, 0.003);
  for (const LeafTraits& l : t.leaves) {
    const int k = static_cast<int>(std::lround(l.insertion_height_m / 0.04)) - 1;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 4);
    EXPECT_EQ(l.rank, k + 1);
    EXPECT_NEAR(l.geometry.length_m, lengths[k], 0.002) << "blade " << k;
    EXPECT_NEAR(l.geometry.width_m, widths[k], 0.001) << "blade " << k;
    // The base is put on the stem's axis, up to a stem radius and half a cell off the blade's
    // own line: 3 degrees, the goal for real leaves.
    EXPECT_NEAR(l.geometry.angle_deg, 30, 3) << "blade " << k;
    EXPECT_NEAR(l.geometry.mesh_area_m2, M_PI / 4 * lengths[k] * widths[k], M_PI / 4 * lengths[k] * widths[k] * 0.05) << "blade " << k;
    EXPECT_NEAR(l.insertion_height_m, 0.04 * (k + 1), 0.004) << "blade " << k;
  }
  // Haun: four ranks, the last 0.07 of the one before's 0.10.
  EXPECT_NEAR(t.plant.haun_stage, 3 + 0.07 / 0.10, 0.05);
}

TEST(Organs, ATrifoliateIsThreeLeaflets) {
  // A 3 mm stem 15 cm tall; at 8 cm a 5 cm petiole rising at 45 degrees, at its end three flat
  // elliptical leaflets (6 cm long, 3.5 cm wide) fanned 70 degrees apart, touching at their
  // bases. With split_leaflets the leaf's three tips are three leaflets. Each leaflet's length
  // is short by the shared base, whose cells go to the nearest leaflet: up to 5 mm, and the tip's
  // half cell: 6 mm. The petiole leaves the stem through the junction's slices: 8 mm.
  Cloud c;
  AddStem(c, 0.0015, 0, 0.15);
  const Eigen::Vector3d start(0, 0, 0.08), dir = Eigen::Vector3d(1, 0, 1).normalized();
  for (double s = 0.002; s <= 0.05; s += 0.0005)
    for (int k = 0; k < 8; ++k) {
      const double a = 2 * M_PI * k / 8;
      const Eigen::Vector3d side = Eigen::Vector3d(0, std::cos(a), 0) + std::sin(a) * Eigen::Vector3d(-1, 0, 1).normalized();
      c.xyz.push_back((start + s * dir + 0.0008 * side).cast<float>());
    }
  const Eigen::Vector3d tip = start + 0.05 * dir;
  for (double az : {-70.0, 0.0, 70.0}) AddBlade(c, tip, az * M_PI / 180, -0.1, 0.06, 0.035);
  OrganOptions options;
  options.split_leaflets = 1;
  auto seg = SegmentOrgans(c, options);
  ASSERT_TRUE(seg);
  const OrganTraits t = MeasureOrganTraits(c, *seg);
  ASSERT_EQ(t.plant.leaf_count, 3);
  for (const LeafTraits& l : t.leaves) {
    EXPECT_NEAR(l.geometry.length_m, 0.06, 0.006) << "leaflet " << l.instance;
    EXPECT_EQ(l.rank, 1) << "one node";
    EXPECT_NEAR(l.insertion_height_m, 0.08, 0.008) << "where the petiole leaves the stem";
  }
}

// A plant-synth plant sampled evenly, segmented, and scored against its own labels.
struct Scored {
  OrganEvaluation evaluation;
  OrganTraits traits;
  std::vector<synth::LeafTruth> truth;
  nlohmann::ordered_json ground;
};

Scored SegmentSynthetic(const char* species, const char* stage, double density, uint64_t sample_seed) {
  synth::PlantSpec spec;
  spec.species = species;
  spec.stage = stage;
  spec.seed = sample_seed;  // a plant of its own each time, sampled its own way
  auto plant = synth::GeneratePlant(spec);
  EXPECT_TRUE(plant);
  synth::SampleOptions sample;
  sample.density_per_m2 = density;
  sample.seed = sample_seed;
  const Cloud cloud = synth::SampleMesh(plant->plant, sample);
  auto seg = SegmentOrgans(cloud, OrganOptionsFor(species));
  EXPECT_TRUE(seg);
  Scored s;
  s.traits = MeasureOrganTraits(cloud, *seg);
  LabelledPoints predicted{cloud.xyz, seg->organ_of_point, seg->instance_of_point};
  LabelledPoints truth{cloud.xyz, {}, {}};
  for (float v : cloud.scalars.at("organ")) truth.organ.push_back(static_cast<int>(v));
  for (float v : cloud.scalars.at("instance")) truth.instance.push_back(static_cast<int>(v));
  s.evaluation = EvaluateOrgans(predicted, truth);
  s.truth = plant->leaves;
  s.ground = synth::GroundTruth(*plant);
  return s;
}

struct Case {
  const char* species;
  const char* stage;
  double f_floor;  // mean leaf-instance F-score today's method reaches, less a margin
};
class SyntheticOrgans : public ::testing::TestWithParam<Case> {};

// Plants of five species, six plants each: the leaves are found as instances. The floors are
// today's method's, measured on these plants (mean F: soybean V3 0.98, V5 0.86, cotton V3 0.98,
// V6 0.94, wheat V3 1.0, V5 0.93, maize V3 1.0, V5 0.96, sorghum V3 1.0, V8 0.95; mean leaf
// IoU 0.87-0.99), held so that it does not get worse; they are not yet the goal (F 0.95 on
// every plant). Wheat V5 was 0.97 before its culms were traced through the slices they share
// with leaves: a stem that runs on along its line now cuts one leaf in two on 2 of 6 plants.
// Maize at V8 (half-metre leaves arching over each other) is not held yet: F 0.84 with leaves
// cut in two.
TEST_P(SyntheticOrgans, LeavesAreFoundAsInstances) {
  double f = 0, iou = 0;
  const int samplings = 6;
  for (uint64_t seed = 1; seed <= samplings; ++seed) {
    const Scored s = SegmentSynthetic(GetParam().species, GetParam().stage, 500000, seed);
    f += s.evaluation.instances.f_score / samplings;
    iou += s.evaluation.semantic_iou.at("leaf") / samplings;
    EXPECT_NEAR(s.traits.plant.leaf_count, static_cast<double>(s.truth.size()), 2) << "plant " << seed;
  }
  std::printf("%s %s: mean leaf F %.3f, leaf IoU %.3f\n", GetParam().species, GetParam().stage, f, iou);
  EXPECT_GE(f, GetParam().f_floor);
  EXPECT_GE(iou, 0.80);
}

INSTANTIATE_TEST_SUITE_P(Species, SyntheticOrgans,
                         ::testing::Values(Case{"soybean", "V3", 0.9}, Case{"soybean", "V5", 0.8}, Case{"cotton", "V3", 0.9},
                                           Case{"cotton", "V6", 0.9}, Case{"wheat", "V3", 0.9}, Case{"wheat", "V5", 0.9},
                                           Case{"maize", "V3", 0.9}, Case{"maize", "V5", 0.85}, Case{"sorghum", "V3", 0.85},
                                           Case{"sorghum", "V8", 0.85}),
                         [](const auto& info) { return std::string(info.param.species) + "_" + info.param.stage; });

// The same plants sampled at 200,000 points per m^2 (points a median 1 mm apart, as a field
// cloud or a coarse scan has them): the graph grows with the spacing (1.25 times here) for the
// species whose settings say so. Measured mean leaf-instance F with and without that: cotton V6
// 0.84 and 0.45, soybean V3 0.96 and 0.78, maize V5 0.985 and 0.66 (a graph as fine as the points
// cuts leaves into pieces); wheat V5 0.95 and 0.97 (larger cells join a culm to the leaf blades
// beside it), so wheat's settings keep the graph as it is. Held: each species' own setting is
// within 0.01 of the better of the two, and the floors below.
TEST(SparseOrgans, TheGraphGrowsWithThePointSpacing) {
  const std::map<std::string, double> floor = {{"cotton", 0.75}, {"soybean", 0.85}, {"wheat", 0.9}, {"maize", 0.9}};
  for (const char* species : {"cotton", "soybean", "wheat", "maize"}) {
    const char* stage = std::string(species) == "cotton" ? "V6" : std::string(species) == "soybean" ? "V3" : "V5";
    double scaled = 0, fixed = 0;
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      synth::PlantSpec spec;
      spec.species = species;
      spec.stage = stage;
      spec.seed = seed;
      auto plant = synth::GeneratePlant(spec);
      synth::SampleOptions sample;
      sample.density_per_m2 = 200000;
      sample.seed = seed;
      const Cloud cloud = synth::SampleMesh(plant->plant, sample);
      LabelledPoints truth{cloud.xyz, {}, {}};
      for (float v : cloud.scalars.at("organ")) truth.organ.push_back(static_cast<int>(v));
      for (float v : cloud.scalars.at("instance")) truth.instance.push_back(static_cast<int>(v));
      for (double scale : {1.0, 0.0}) {
        OrganOptions o = OrganOptionsFor(species);
        o.scale_to_spacing = scale;
        auto seg = SegmentOrgans(cloud, o);
        ASSERT_TRUE(seg);
        const double f = EvaluateOrgans({cloud.xyz, seg->organ_of_point, seg->instance_of_point}, truth).instances.f_score / 6;
        (scale > 0 ? scaled : fixed) += f;
      }
    }
    const bool scales = OrganOptionsFor(species).scale_to_spacing > 0;
    const double own = scales ? scaled : fixed;
    std::printf("%s %s at 200k/m^2: mean leaf F %.3f scaled to the spacing, %.3f not (its setting: %s)\n", species, stage, scaled, fixed,
                scales ? "scaled" : "not");
    EXPECT_GE(own, std::max(scaled, fixed) - 0.01) << species;
    EXPECT_GE(own, floor.at(species)) << species;
  }
}

// Wheat's culms all rise from the crown, where they part 3-4 cm up wrapped in their leaves'
// bases (plant-synth's culms lean 14 degrees from one base point, as tillers fan out of a real
// crown). A true culm counts as found when one predicted stem holds at least half of its points
// above the crown (below it every culm is one stem, which no cloud resolves) and no other culm
// was found in that stem. Measured over seeds 1-6 (the clouds are the same on every run): V5 12
// of 18 culms, V7 23 of 30, the main stem taken as the main one in 3 and 5 of 6 plants.
// Tracing the crown's slices by their direction alone, and a stem only through its own
// children in the level-set tree, found 5 of 18 and 1 of 30, and the main stem in 1 and 0
// plants. Held: 10 and 18 culms (a fifth below the measure, for a change of settings that moves
// a culm or two), and the main stem in 3 and 4 plants. The goal is all of them.
TEST(Tillers, WheatCulmsAreTracedFromTheCrown) {
  for (const char* stage : {"V5", "V7"}) {
    int culms_true = 0, culms_found = 0, mains_found = 0;
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      synth::PlantSpec spec;
      spec.species = "wheat";
      spec.stage = stage;
      spec.seed = seed;
      auto plant = synth::GeneratePlant(spec);
      synth::SampleOptions sample;
      sample.seed = seed;
      const Cloud cloud = synth::SampleMesh(plant->plant, sample);
      auto seg = SegmentOrgans(cloud, OrganOptionsFor("wheat"));
      ASSERT_TRUE(seg);
      const std::vector<float>& organ = cloud.scalars.at("organ");
      const std::vector<float>& instance = cloud.scalars.at("instance");
      std::map<int, std::map<int, int>> held;  // true culm -> predicted stem -> points above the crown
      std::map<int, int> culm_points;
      for (size_t i = 0; i < cloud.size(); ++i) {
        if (static_cast<int>(organ[i]) != static_cast<int>(OrganClass::kStem) || cloud.xyz[i].z() < 0.04f) continue;
        const int culm = static_cast<int>(instance[i]);
        ++culm_points[culm];
        if (seg->organ_of_point[i] == static_cast<int>(OrganClass::kStem)) ++held[culm][seg->instance_of_point[i]];
      }
      std::set<int> used;
      for (const auto& [culm, points] : culm_points) {
        int best = -1, most = 0;
        for (const auto& [stem, n] : held[culm])
          if (n > most) most = n, best = stem;
        const bool found = 2 * most >= points && used.insert(best).second;
        ++culms_true, culms_found += found;
        if (culm == 0) mains_found += found && best == 0;  // the main stem is the first
      }
    }
    std::printf("wheat %s: %d of %d culms found, the main stem as the main one in %d of 6 plants\n", stage, culms_found, culms_true, mains_found);
    EXPECT_GE(culms_found, std::string(stage) == "V5" ? 10 : 18) << stage;
    EXPECT_GE(mains_found, std::string(stage) == "V5" ? 3 : 4) << stage;
  }
}

// Three organs of 100 points each, 1 cm apart on a line: a stem and two leaves.
LabelledPoints ThreeOrgans() {
  LabelledPoints l;
  for (int organ = 0; organ < 3; ++organ)
    for (int i = 0; i < 100; ++i) {
      l.xyz.emplace_back(0.01f * organ, 0.0001f * i, 0.0f);
      l.organ.push_back(organ == 0 ? static_cast<int>(OrganClass::kStem) : static_cast<int>(OrganClass::kLeaf));
      l.instance.push_back(organ == 0 ? 0 : organ - 1);
    }
  return l;
}

TEST(OrganEvaluation, RenumberedInstancesScorePerfectly) {
  const LabelledPoints truth = ThreeOrgans();
  LabelledPoints predicted = truth;
  for (int& i : predicted.instance) i += 7;
  const OrganEvaluation e = EvaluateOrgans(predicted, truth);
  EXPECT_EQ(e.instances.truth, 2);
  EXPECT_EQ(e.instances.matched, 2);
  EXPECT_DOUBLE_EQ(e.instances.f_score, 1.0);
  EXPECT_DOUBLE_EQ(e.instances.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(e.semantic_iou.at("leaf"), 1.0);
  EXPECT_DOUBLE_EQ(e.semantic_iou.at("stem"), 1.0);
}

TEST(OrganEvaluation, TwoLeavesMergedMatchOneAtHalfIou) {
  // The merged prediction overlaps each true leaf by 100 of 200 points: IoU 0.5, which matches
  // one of them; half the stem called a leaf of its own matches none. Precision 1/2, recall 1/2,
  // F = 1/2. Stem IoU 50/100, leaf IoU 200/250.
  const LabelledPoints truth = ThreeOrgans();
  LabelledPoints predicted = truth;
  for (size_t i = 100; i < 300; ++i) predicted.instance[i] = 5;
  for (size_t i = 50; i < 100; ++i) predicted.organ[i] = static_cast<int>(OrganClass::kLeaf), predicted.instance[i] = 9;
  const OrganEvaluation e = EvaluateOrgans(predicted, truth);
  EXPECT_EQ(e.instances.predicted, 2);
  EXPECT_EQ(e.instances.matched, 1);
  EXPECT_NEAR(e.instances.f_score, 0.5, 1e-12);
  EXPECT_NEAR(e.semantic_iou.at("stem"), 0.5, 1e-12);
  EXPECT_NEAR(e.semantic_iou.at("leaf"), 200.0 / 250, 1e-12);
}

TEST(OrganEvaluation, TruthWithoutClassesIsComparedOnInstances) {
  LabelledPoints truth = ThreeOrgans();
  truth.organ.clear();
  const LabelledPoints predicted = ThreeOrgans();
  const OrganEvaluation e = EvaluateOrgans(predicted, truth);
  EXPECT_TRUE(e.instances_only);
  EXPECT_TRUE(e.semantic_iou.empty());
  // The truth's stem (instance 0) and first leaf (instance 0) share a label: one instance of 200
  // points, against the prediction's stem+leaf0 (instance 0) and leaf1 (instance 1).
  EXPECT_EQ(e.instances.truth, 2);
  EXPECT_EQ(e.instances.matched, 2);
}

TEST(OrganEvaluation, CloudsInDifferentFramesAreNamed) {
  const LabelledPoints truth = ThreeOrgans();
  LabelledPoints predicted = truth;
  for (auto& p : predicted.xyz) p.x() += 1.0f;
  const OrganEvaluation e = EvaluateOrgans(predicted, truth);
  EXPECT_EQ(e.points_unmatched, predicted.xyz.size());
  ASSERT_FALSE(e.notes.empty());
  EXPECT_NE(e.notes.back().find("same frame"), std::string::npos) << e.notes.back();
}

TEST(Organs, TheRigFileKnowsTheSpeciesTheOrganStepKnows) {
  // The rig library may not include the trait engine, so it keeps its own list: the two agree.
  ASSERT_EQ(std::size(rig::PlantOptions::kSpeciesNames), std::size(kOrganSpecies));
  for (size_t i = 0; i < std::size(kOrganSpecies); ++i) EXPECT_STREQ(rig::PlantOptions::kSpeciesNames[i], kOrganSpecies[i]);
}

TEST(OctreeBaseline, OrgansPartedByAGapAreComponentsClassedByShape) {
  // A stem, and a blade whose base stops 1 cm short of it (a scan's occlusion gap): two
  // components at 4 mm cells, the long thin one a stem, the flat one a leaf; a speck beside the
  // blade is too small to be an organ and joins it.
  Cloud c;
  AddStem(c, 0.0015, 0, 0.15);
  AddBlade(c, {0.012, 0, 0.08}, 0, 0.2, 0.06, 0.03);
  // The speck: eight points in a tenth of a millimetre, 10 mm off the blade's edge (half-width 14.5 mm there):
  // a cell apart from the blade's cells, within two.
  for (int k = 0; k < 8; ++k) c.xyz.emplace_back(0.0515 + 0.00002 * k, 0.0245, 0.0877);
  const LabelledPoints l = OctreeBaseline(c);
  std::map<int, std::set<int>> classes;
  for (size_t i = 0; i < c.size(); ++i)
    if (l.instance[i] >= 0) classes[l.instance[i]].insert(l.organ[i]);
  ASSERT_EQ(classes.size(), 2u);
  EXPECT_EQ(l.organ[0], static_cast<int>(OrganClass::kStem));
  EXPECT_EQ(l.organ[c.size() - 1], static_cast<int>(OrganClass::kLeaf)) << "the speck joined the blade";
  EXPECT_EQ(l.instance[c.size() - 1], l.instance[c.size() - 20]);
}

TEST(OctreeBaseline, ItsOrgansAreMeasuredLikeTheGeodesicMethods) {
  // The same stem and gapped blade: through SegmentationFromLabels the baseline's two organs get
  // the same traits as any segmentation's. The blade is 60 mm long, rising at 0.2 rad from 8 cm;
  // its base is its point nearest the stem, 12 mm off the axis. Length within 3 mm (the midrib
  // is sampled every 4 mm level set, whose centroids cut the pointed ends' last half-slices), the
  // angle within 2 degrees of 0.2 rad (11.5 degrees: the midpoint of a straight blade lies on it),
  // insertion within 2 mm of 80 mm (the blade's base cell).
  Cloud c;
  AddStem(c, 0.0015, 0, 0.15);
  AddBlade(c, {0.012, 0, 0.08}, 0, 0.2, 0.06, 0.03);
  const OrganSegmentation s = SegmentationFromLabels(c, OctreeBaseline(c));
  const OrganTraits t = MeasureOrganTraits(c, s);
  ASSERT_EQ(t.stems.size(), 1u);
  EXPECT_NEAR(t.stems[0].height_m, 0.15, 0.002);
  ASSERT_EQ(t.leaves.size(), 1u);
  const LeafTraits& leaf = t.leaves[0];
  EXPECT_EQ(leaf.stem, 0);
  EXPECT_NEAR(leaf.geometry.length_m, 0.06, 0.003);
  EXPECT_NEAR(leaf.geometry.angle_deg, 0.2 * 180 / M_PI, 2.0);
  EXPECT_NEAR(leaf.insertion_height_m, 0.08, 0.002);
  EXPECT_TRUE(s.notes.empty());
}

TEST(Organs, TwoPlantsInOneCloudAreNamed) {
  // Two stems with a blade each, 12 cm apart: one line says so and where the other stands; the
  // one on the z axis is measured. A single plant whose leaf droops to the bottom is not two.
  Cloud one;
  AddStem(one, 0.0015, 0, 0.15);
  AddBlade(one, {0.0015, 0, 0.08}, 0, -0.9, 0.1, 0.03);  // its tip reaches down to 1 cm
  auto alone = SegmentOrgans(one);
  ASSERT_TRUE(alone);
  for (const std::string& n : alone->notes) EXPECT_EQ(n.find("plants"), std::string::npos) << n;
  Cloud two = one;
  const size_t first = two.size();
  AddStem(two, 0.0015, 0, 0.15);
  AddBlade(two, {0.0015, 0, 0.1}, M_PI, 0.3, 0.06, 0.03);
  for (size_t i = first; i < two.size(); ++i) two.xyz[i].y() += 0.12f;
  auto both = SegmentOrgans(two);
  ASSERT_TRUE(both);
  std::string said;
  for (const std::string& n : both->notes) said += n;
  EXPECT_NE(said.find("2 plants"), std::string::npos) << said;
  EXPECT_NE(said.find("(0.000, 0.120)"), std::string::npos) << said;
}

TEST(Organs, BadInputIsNamed) {
  EXPECT_NE(SegmentOrgans(Cloud{}).error().message.find("no points"), std::string::npos);
  OrganOptions bad;
  EXPECT_FALSE(bad.Set("slice_mm", 4));
  EXPECT_NE(bad.Set("slice_mm", 4).error().message.find("slice_m"), std::string::npos) << "lists the settings";
  EXPECT_FALSE(bad.Set("link_radius_m", 0.001)) << "no wider than the cells: nothing would be joined";
  // A plant far from the origin is still measured, with a note on its base.
  Cloud c;
  AddStem(c, 0.0015, 0, 0.1);
  AddBlade(c, {0.0015, 0, 0.05}, 0, 0.5, 0.05, 0.02);
  for (auto& p : c.xyz) p.x() += 0.5f;
  auto seg = SegmentOrgans(c);
  ASSERT_TRUE(seg);
  const OrganTraits t = MeasureOrganTraits(c, *seg);
  EXPECT_EQ(t.plant.leaf_count, 1);
  ASSERT_FALSE(t.notes.empty());
  EXPECT_NE(t.notes.front().find("z axis"), std::string::npos) << t.notes.front();
}

}  // namespace
}  // namespace phenorig::traits
