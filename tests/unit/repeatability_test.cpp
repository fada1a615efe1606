// Repeatability of a trait from repeated scans: the intraclass correlation on the worked
// example of its defining paper, and on repeat scans whose noise is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/repeatability.hpp"

namespace phenorig::analysis {
namespace {

TEST(Repeatability, ShroutAndFleissWorkedExample) {
  // Shrout and Fleiss (1979), Table 2: six targets rated by four judges. ICC(2,1) = 0.29, and
  // its 95 % interval (0.02, 0.76) as the paper's formulas give it (to the two decimals quoted).
  const std::vector<std::vector<double>> ratings = {{9, 2, 5, 8}, {6, 1, 3, 2}, {8, 4, 6, 8}, {7, 1, 2, 6}, {10, 5, 6, 9}, {6, 2, 4, 7}};
  auto r = MeasureRepeatability(ratings);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->icc, 0.29, 0.005);
  EXPECT_NEAR(r->ci_low, 0.02, 0.01);
  EXPECT_NEAR(r->ci_high, 0.76, 0.01);
  EXPECT_NEAR(r->ms_plants, 11.24, 0.01) << "the paper's between-targets mean square";
  EXPECT_NEAR(r->ms_repeats, 32.49, 0.01) << "between judges";
  EXPECT_NEAR(r->ms_error, 1.02, 0.01) << "residual";
}

TEST(Repeatability, RepeatScansGiveTheIccTheirNoiseImplies) {
  // 30 plants whose canopy volumes spread with sd 2 L, each scanned 3 times with re-placement
  // noise of sd 0.5 L: the true ICC is 4 / (4 + 0.25) = 0.941. Over 20 trials its 95 % interval
  // holds the truth in at least 17 (19 expected), the CV is near 0.5 / 10 = 5 %, and the SDC
  // near 1.96 sqrt(2) 0.5 = 1.39 L.
  std::mt19937 rng(31);
  std::normal_distribution<double> plant(10, 2), noise(0, 0.5);
  int covered = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<double>> v;
    for (int i = 0; i < 30; ++i) {
      const double truth = plant(rng);
      v.push_back({truth + noise(rng), truth + noise(rng), truth + noise(rng)});
    }
    auto r = MeasureRepeatability(v);
    ASSERT_TRUE(r);
    covered += r->ci_low <= 4 / 4.25 && 4 / 4.25 <= r->ci_high;
    EXPECT_NEAR(r->cv, 0.05, 0.015);
    EXPECT_NEAR(r->sdc, 1.39, 0.4);
  }
  EXPECT_GE(covered, 17);
}

TEST(Repeatability, AnUnbalancedOrTooSmallDesignIsNamed) {
  EXPECT_FALSE(MeasureRepeatability({{1, 2}}));
  auto unbalanced = MeasureRepeatability({{1, 2}, {3, 4, 5}});
  ASSERT_FALSE(unbalanced);
  EXPECT_NE(unbalanced.error().message.find("plant 2 has 3 repeats where the first has 2"), std::string::npos);
  EXPECT_FALSE(MeasureRepeatability({{2, 2}, {2, 2}}));
}

}  // namespace
}  // namespace phenorig::analysis
