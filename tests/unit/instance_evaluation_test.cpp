// Plant-instance scores by Liu et al. (2026)'s definitions, on labellings whose every count is
// known: a perfect one, two plants merged, one split, a spurious instance on the ground, a
// plant a few points short of complete on either side of the tolerance; and HDBSCAN's edge cases.
#include <gtest/gtest.h>

#include <random>

#include "traits/field/instance_evaluation.hpp"
#include "traits/segment/hdbscan.hpp"

namespace phenorig::traits {
namespace {

// Plants 0..n-1 of `size` points each, then `ground` ground points (-1).
std::vector<int> Truth(int n, int size, int ground) {
  std::vector<int> t;
  for (int k = 0; k < n; ++k) t.insert(t.end(), static_cast<size_t>(size), k);
  t.insert(t.end(), static_cast<size_t>(ground), -1);
  return t;
}

TEST(ScoreInstances, APerfectLabellingScoresOne) {
  std::vector<int> truth = Truth(5, 100, 50), predicted = truth;
  for (int& p : predicted) p = p >= 0 ? 4 - p : -1;  // numbered otherwise: only the partition counts
  const InstanceScores s = ScoreInstances(truth, predicted);
  EXPECT_EQ(s.truth, 5u);
  EXPECT_EQ(s.predicted, 5u);
  EXPECT_EQ(s.tp, 5u);
  EXPECT_EQ(s.fp + s.fn, 0u);
  EXPECT_DOUBLE_EQ(s.f_score, 1);
  EXPECT_DOUBLE_EQ(s.iou, 1);
}

TEST(ScoreInstances, TwoPlantsInOneInstanceAreOneFalsePositiveAndOneFalseNegative) {
  const std::vector<int> truth = Truth(4, 100, 0);
  std::vector<int> predicted = truth;
  for (size_t i = 100; i < 200; ++i) predicted[i] = 0;  // plant 1 taken into plant 0's instance
  // Plant 0: complete but its instance is half plant 1's: FP. Plant 1: assigned to a neighbour: FN.
  const InstanceScores s = ScoreInstances(truth, predicted);
  EXPECT_EQ(s.tp, 2u);
  EXPECT_EQ(s.fp, 1u);
  EXPECT_EQ(s.fn, 1u);
  EXPECT_DOUBLE_EQ(s.precision, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.recall, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.iou, (0.5 + 0.5 + 1 + 1) / 4);  // plants 0 and 1 each overlap the 200-point instance by half
}

TEST(ScoreInstances, ASplitPlantIsAFalseNegativeAndItsFragmentAFalsePositive) {
  const std::vector<int> truth = Truth(3, 100, 0);
  std::vector<int> predicted = truth;
  for (size_t i = 0; i < 40; ++i) predicted[i] = 7;  // 40 % of plant 0 in its own instance
  const InstanceScores s = ScoreInstances(truth, predicted);
  EXPECT_EQ(s.predicted, 4u);
  EXPECT_EQ(s.tp, 2u);
  EXPECT_EQ(s.fn, 1u);
  EXPECT_EQ(s.fp, 2u) << "the 60 % and the 40 % pieces: neither holds the plant whole";
}

TEST(ScoreInstances, AnInstanceOnTheGroundIsAFalsePositive) {
  const std::vector<int> truth = Truth(2, 100, 100);
  std::vector<int> predicted = truth;
  for (size_t i = 200; i < 260; ++i) predicted[i] = 5;
  const InstanceScores s = ScoreInstances(truth, predicted);
  EXPECT_EQ(s.tp, 2u);
  EXPECT_EQ(s.fp, 1u);
  EXPECT_EQ(s.fn, 0u);
}

TEST(ScoreInstances, ThePlantsToleranceDecidesWhetherAFewMissingPointsMatter) {
  const std::vector<int> truth = Truth(2, 100, 0);
  std::vector<int> predicted = truth;
  for (size_t i = 0; i < 5; ++i) predicted[i] = -1;  // 5 % of plant 0 unassigned
  EXPECT_EQ(ScoreInstances(truth, predicted, 0.10).tp, 2u);
  EXPECT_EQ(ScoreInstances(truth, predicted, 0.01).tp, 1u);
  EXPECT_EQ(ScoreInstances(truth, predicted, 0.01).fn, 1u);
}

TEST(Hdbscan, TooFewPointsAreNoiseAndTwoApartBlobsTwoClusters) {
  Cloud few;
  for (int i = 0; i < 4; ++i) few.xyz.emplace_back(static_cast<float>(i), 0.0f, 0.0f);
  const Clustering none = Hdbscan(few, 5);
  EXPECT_EQ(none.clusters, 0);
  EXPECT_EQ(none.noise, 4u);

  std::mt19937 rng(4);
  std::normal_distribution<float> g(0, 0.01f);
  Cloud two;
  for (int i = 0; i < 200; ++i) two.xyz.emplace_back(g(rng) + (i < 100 ? 0.0f : 1.0f), g(rng), g(rng));
  const Clustering c = Hdbscan(two, 8);
  ASSERT_EQ(c.clusters, 2);
  for (int i = 1; i < 100; ++i) EXPECT_TRUE(c.labels[i] == c.labels[0] || c.labels[i] == -1);
  EXPECT_NE(c.labels[0], c.labels[150]);
}

}  // namespace
}  // namespace phenorig::traits
