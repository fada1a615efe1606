// Synthetic plants: the trait engine on sampled clouds against the ground truth computed from
// the mesh, for every species at several stages.
//
// Tolerances: clouds are sampled at 2,000,000 points per m^2 (0.7 mm apart). The sampled
// extremes of a tapering leaf tip fall short of the mesh's: a wheat tip narrows as s^0.6, so the
// first sample lies about (1.6 L^0.6 / (W density))^(1/1.6) = 1.2 mm from it (L 0.2 m, W 14 mm),
// twice per extent and more in the tail, hence 5 mm on heights and extents; hull volumes and areas lose the slivers between the sampled and the true
// extreme points: 3 %, the bound the end-to-end scan is held to. The centroid is a mean of N
// points: 5 standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "plant-synth/field.hpp"
#include "plant-synth/ground_truth.hpp"
#include "plant-synth/plant.hpp"
#include "plant-synth/sample.hpp"
#include "traits/measure/canopy_parameters.hpp"

namespace phenorig::synth {
namespace {

struct Case {
  const char* species;
  const char* stage;
};

class SyntheticPlant : public ::testing::TestWithParam<Case> {};

TEST_P(SyntheticPlant, TraitsMatchTheGroundTruth) {
  PlantSpec spec;
  spec.species = GetParam().species;
  spec.stage = GetParam().stage;
  spec.seed = 7;
  auto plant = GeneratePlant(spec);
  ASSERT_TRUE(plant) << plant.error().message;
  const auto truth = GroundTruth(*plant);
  SampleOptions sample;
  sample.density_per_m2 = 2000000;
  const traits::Cloud cloud = SampleMesh(plant->plant, sample);
  auto measured = traits::MeasureCanopy(cloud);
  ASSERT_TRUE(measured) << measured.error().message;
  std::map<std::string, double> v;
  for (const auto& t : *measured) v[t.key] = t.value;
  const std::string what = std::string(spec.species) + " " + spec.stage;
  for (const char* key : {"plant_height_m", "plant_length_m", "plant_width_m"})
    EXPECT_NEAR(v[key], truth[key].get<double>(), 0.005) << what << " " << key;
  double mean = 0, sq = 0;
  for (const auto& p : cloud.xyz) mean += p.z();
  mean /= static_cast<double>(cloud.size());
  for (const auto& p : cloud.xyz) sq += (p.z() - mean) * (p.z() - mean);
  const double standard_error = std::sqrt(sq / static_cast<double>(cloud.size())) / std::sqrt(static_cast<double>(cloud.size()));
  EXPECT_NEAR(v["centroid_height_m"], truth["centroid_height_m"].get<double>(), 5 * standard_error) << what;
  for (const char* key : {"convex_hull_volume_m3", "convex_hull_area_m2", "top_convex_hull_area_m2", "side_convex_hull_area_m2"})
    EXPECT_NEAR(v[key], truth[key].get<double>(), truth[key].get<double>() * 0.03) << what << " " << key;
}

INSTANTIATE_TEST_SUITE_P(EverySpecies, SyntheticPlant,
                         ::testing::Values(Case{"soybean", "V2"}, Case{"soybean", "V5"}, Case{"soybean", "R4"},
                                           Case{"cotton", "V2"}, Case{"cotton", "V5"}, Case{"wheat", "V3"},
                                           Case{"wheat", "V6"}, Case{"maize", "V5"}, Case{"sorghum", "V6"}),
                         [](const auto& info) { return std::string(info.param.species) + "_" + info.param.stage; });

TEST(PlantSynth, SameSeedSamePlantOtherSeedOtherPlant) {
  PlantSpec spec;
  spec.stage = "V4";
  const auto a = GroundTruth(*GeneratePlant(spec));
  const auto b = GroundTruth(*GeneratePlant(spec));
  EXPECT_EQ(a["leaves"].dump(), b["leaves"].dump()) << "the same mesh, to the bit";
  // The hull goes through CGAL, whose randomised insertion order may change the last bits.
  EXPECT_NEAR(a["convex_hull_volume_m3"].get<double>(), b["convex_hull_volume_m3"].get<double>(), 1e-15);
  spec.seed = 2;
  EXPECT_NE(GroundTruth(*GeneratePlant(spec))["leaves"].dump(), a["leaves"].dump());
}

TEST(PlantSynth, OrganCountsFollowTheStage) {
  PlantSpec soy;
  soy.stage = "V5";
  EXPECT_EQ(GeneratePlant(soy)->leaves.size(), 2u + 3 * 5) << "unifoliate pair and five trifoliates";
  PlantSpec wheat;
  wheat.species = "wheat";
  wheat.stage = "V6";
  auto w = GeneratePlant(wheat);
  EXPECT_EQ(w->tiller_count, 4) << "tillers from the fourth leaf on";
  PlantSpec maize;
  maize.species = "maize";
  maize.stage = "V6";
  auto m = GeneratePlant(maize);
  ASSERT_EQ(m->leaves.size(), 6u) << "one leaf a collar";
  for (size_t k = 1; k < m->leaves.size(); ++k) {
    EXPECT_EQ(m->leaves[k].rank, static_cast<int>(k) + 1);
    EXPECT_GT(m->leaves[k].insertion_height_m, m->leaves[k - 1].insertion_height_m) << "ligules rise up the stem";
  }
  PlantSpec bad;
  bad.stage = "R2";
  bad.species = "cotton";
  EXPECT_NE(GeneratePlant(bad).error().message.find("use V1 to V12"), std::string::npos);
}

// A plant grown along a law: its truth (computed from the mesh, as for any plant) has the law's
// Haun stage, thermal time / phyllochron, to the midrib's discretisation, and the law's height
// exactly (the plant is scaled to it); a leaf appears every phyllochron.
TEST(PlantSynth, APlantGrownAlongALawHasItsHaunStageAndHeight) {
  for (const char* species : {"wheat", "maize"})
    for (double tt : {200.0, 430.0, 760.0}) {  // not within 5 % of a phyllochron past a leaf, which is not yet seen
      PlantSpec spec;
      spec.species = species;
      spec.growth.thermal_time_cd = tt;
      spec.growth.phyllochron_cd = 90;
      auto plant = GeneratePlant(spec);
      ASSERT_TRUE(plant) << plant.error().message;
      const auto truth = GroundTruth(*plant);
      EXPECT_NEAR(truth["haun_stage"].get<double>(), tt / 90, 0.01) << species << " at " << tt;
      EXPECT_NEAR(truth["plant_height_m"].get<double>(), spec.growth.HeightAt(tt), 1e-9) << species << " at " << tt;
      int main_stem = 0;
      for (const LeafTruth& l : plant->leaves) main_stem += l.tiller == 0;
      EXPECT_EQ(main_stem, static_cast<int>(std::floor(tt / 90)) + 1) << species << " at " << tt;
    }
  PlantSpec cotton;
  cotton.species = "cotton";
  cotton.growth.thermal_time_cd = 300;
  EXPECT_FALSE(GeneratePlant(cotton)) << "Haun stages are the grasses'";
  PlantSpec early;
  early.species = "wheat";
  early.growth.thermal_time_cd = 50;
  auto refused = GeneratePlant(early);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("from 2 to 12 leaves"), std::string::npos) << refused.error().message;
}

TEST(PlantSynth, SampledPointsCarryTheirLeafAndAreaShare) {
  PlantSpec spec;
  spec.stage = "V3";
  auto plant = GeneratePlant(spec);
  SampleOptions sample;
  sample.density_per_m2 = 500000;
  const traits::Cloud c = SampleMesh(plant->plant, sample);
  std::map<int, size_t> per_leaf;
  for (size_t i = 0; i < c.size(); ++i)
    if (c.scalars.at("organ")[i] == static_cast<float>(Organ::kLeaf)) ++per_leaf[static_cast<int>(c.scalars.at("instance")[i])];
  ASSERT_EQ(per_leaf.size(), plant->leaves.size());
  for (const LeafTruth& l : plant->leaves) {
    // Poisson counts: the expected count is area x density, within 5 standard deviations.
    const double expected = l.area_m2 * sample.density_per_m2;
    EXPECT_NEAR(static_cast<double>(per_leaf[l.instance]), expected, 5 * std::sqrt(expected)) << "leaf " << l.instance;
  }
}

}  // namespace
}  // namespace phenorig::synth

namespace phenorig {

// A synthetic field: every plant sampled and labelled, its truth what its own points show, each
// plot's polygon around its plants, ground points on the soil's surface; a spec that cannot be
// planted refused.
TEST(PlantSynthField, TruthMatchesTheLabelledPointsAndThePlotsHoldTheirPlants) {
  synth::FieldSpec spec;
  spec.plots = 2;
  spec.rows = 2;
  spec.plants_per_row = 3;
  auto field = synth::GenerateField(spec);
  ASSERT_TRUE(field) << field.error().message;
  ASSERT_EQ(field->truth.size(), 12u);
  const traits::Cloud cloud = synth::SampleField(*field, {});
  EXPECT_EQ(cloud.crs, "EPSG:32614");
  std::vector<double> top(12, 0);
  std::vector<size_t> points(12, 0);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const int k = static_cast<int>(cloud.scalars.at("instance")[i]);
    const double x = cloud.xyz[i].x(), y = cloud.xyz[i].y(), z = cloud.xyz[i].z();
    const double above = z + cloud.origin.z() - spec.origin.z() - field->SoilHeight(x, y);
    if (k < 0) {
      EXPECT_EQ(cloud.scalars.at("ground")[i], 1.0f);
      // The soil is meshed in 2 cm cells: a flat triangle departs from the relief (1 cm waves of
      // 0.35 m, curvature up to 3.2 /m) by at most 3.2 x 0.02^2 / 8 = 0.16 mm.
      EXPECT_NEAR(above, 0, 3e-4) << "a soil point on the soil's surface";
      continue;
    }
    ++points[static_cast<size_t>(k)];
    top[static_cast<size_t>(k)] = std::max(top[static_cast<size_t>(k)], above);
  }
  for (const auto& t : field->truth) {
    EXPECT_GT(points[static_cast<size_t>(t.instance)], 1000u) << "plant " << t.instance;
    // The truth is the mesh's highest vertex; the sampled points reach within a few millimetres of it.
    EXPECT_NEAR(top[static_cast<size_t>(t.instance)], t.height_m, 0.006) << "plant " << t.instance;
    EXPECT_NEAR(t.cotyledon_node_height_m, 0.035, 1e-9) << "cotton's cotyledons at 4 cm on a stem 5 mm in the soil";
    EXPECT_GT(t.biomass_kg, 0);
    const synth::FieldPlot& plot = field->plot_map[static_cast<size_t>(t.plot)];
    EXPECT_TRUE(t.position.x() > plot.corners[0].x() && t.position.x() < plot.corners[2].x() &&
                t.position.y() > plot.corners[0].y() && t.position.y() < plot.corners[2].y())
        << "plant " << t.instance << " inside its plot " << plot.id;
  }
  synth::FieldSpec bad = spec;
  bad.jitter_m = 0.06;  // over half of 10 cm: neighbours could swap places
  EXPECT_FALSE(synth::GenerateField(bad));
}

}  // namespace phenorig
