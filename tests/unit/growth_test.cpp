// Growth curves over weekly scans: each law recovered from its own values, and from eight or
// nine weekly scans with scan-to-scan noise; confidence intervals that hold the truth; the
// phases where the closed forms put them; series built from a traits table; one line for what
// cannot be fitted.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/calendar.hpp"
#include "analysis/growth_report.hpp"
#include "analysis/phyllochron.hpp"

namespace phenorig::analysis {
namespace {

std::vector<double> Weekly(int scans, double first = 7) {
  std::vector<double> x;
  for (int k = 0; k < scans; ++k) x.push_back(first + 7 * k);
  return x;
}

TEST(GrowthCurve, EachLawIsRecoveredFromItsOwnValues) {
  // Canopy volume in litres over 10 weekly scans: K 12 L, r 0.12 per day, x0 day 40, Richards v 0.5.
  const std::vector<double> x = Weekly(10);
  for (GrowthModel m : {GrowthModel::kLogistic, GrowthModel::kGompertz, GrowthModel::kRichards}) {
    std::vector<double> truth = {12, 0.12, 40};
    if (m == GrowthModel::kRichards) truth.push_back(0.5);
    std::vector<double> y;
    for (double v : x) y.push_back(GrowthValue(m, truth, v));
    auto f = FitGrowth(x, y, m);
    ASSERT_TRUE(f) << kGrowthModelNames[static_cast<int>(m)] << ": " << f.error().message;
    for (size_t k = 0; k < truth.size(); ++k)
      EXPECT_NEAR(f->parameters[k].estimate, truth[k], 1e-6 * std::fabs(truth[k])) << kGrowthModelNames[static_cast<int>(m)] << " " << f->parameters[k].name;
    EXPECT_NEAR(f->r2, 1, 1e-12);
  }
}

TEST(GrowthCurve, WeeklyScansWithNoiseGiveTheLawWithinTheFitsPrecision) {
  // Nine weekly scans, each with 3 % multiplicative noise (the repeatability of a reconstructed
  // canopy volume). At this noise the fit's standard errors are about 2 % of K, 1.5 % of x0 and
  // 5 % of r (the rate rests on the two or three scans of the steep part), so over 20 seasons K
  // and x0 come back within 5 % of the law and r within 12 % (about 2.5 standard errors) in at
  // least 17, and each 95 % interval holds the truth in at least 16 of 20 (19 expected).
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0, 0.03);
  const std::vector<double> truth = {12, 0.12, 35};
  int within[3] = {0, 0, 0}, covered[3] = {0, 0, 0};
  for (int season = 0; season < 20; ++season) {
    const std::vector<double> x = Weekly(9);
    std::vector<double> y;
    for (double v : x) y.push_back(GrowthValue(GrowthModel::kLogistic, truth, v) * (1 + noise(rng)));
    auto f = FitGrowth(x, y, GrowthModel::kLogistic);
    ASSERT_TRUE(f) << f.error().message;
    for (int k = 0; k < 3; ++k) {
      within[k] += std::fabs(f->parameters[k].estimate / truth[k] - 1) <= (k == 1 ? 0.12 : 0.05);
      covered[k] += f->parameters[k].ci_low <= truth[k] && truth[k] <= f->parameters[k].ci_high;
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(within[k], 17) << "parameter " << k;
    EXPECT_GE(covered[k], 16) << "parameter " << k;
  }
}

TEST(GrowthCurve, PhasesPartWhereAccelerationPeaks) {
  // Logistic: the third derivative is zero at x0 +- ln(2 + sqrt 3) / r.
  const std::vector<double> x = Weekly(12, 0);
  const std::vector<double> truth = {10, 0.15, 40};
  std::vector<double> y;
  for (double v : x) y.push_back(GrowthValue(GrowthModel::kLogistic, truth, v));
  auto f = FitGrowth(x, y, GrowthModel::kLogistic);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->phases.size(), 3u);
  const double half = std::log(2 + std::sqrt(3.0)) / 0.15;
  EXPECT_NEAR(f->phases[0].to, 40 - half, 0.05);
  EXPECT_NEAR(f->phases[1].to, 40 + half, 0.05);
  EXPECT_EQ(f->phases[1].name, "accelerated");
  EXPECT_NEAR(f->phases[0].from, 0, 1e-9) << "the first phase starts at the first scan";
  // The accelerated phase holds 1/sqrt(3) of K (from 0.211 K to 0.789 K).
  EXPECT_NEAR(f->phases[1].increment, 10 / std::sqrt(3.0), 1e-3);
  EXPECT_NEAR(f->inflection_x, 40, 1e-6);
  EXPECT_NEAR(f->max_rate, 10 * 0.15 / 4, 1e-6);
}

TEST(GrowthCurve, WhatCannotBeFittedIsSaidInOneLine) {
  auto few = FitGrowth({7, 14, 21}, {1, 2, 3}, GrowthModel::kLogistic);
  ASSERT_FALSE(few);
  EXPECT_EQ(few.error().message, "3 point(s) for the 3 parameters of logistic: at least 4 scans are needed");
  auto flat = FitGrowth({7, 14, 21, 28, 35}, {2, 2, 2, 2, 2}, GrowthModel::kGompertz);
  ASSERT_FALSE(flat);
  EXPECT_NE(flat.error().message.find("does not change"), std::string::npos);
  auto falling = FitGrowth({7, 14, 21, 28, 35, 42}, {9, 7, 5, 3, 2, 1}, GrowthModel::kLogistic);
  ASSERT_FALSE(falling) << "a shrinking plant has no rising sigmoid";
  EXPECT_NE(falling.error().message.find("did not converge to a rising curve"), std::string::npos) << falling.error().message;
}

TEST(Calendar, DaysAreExactAcrossMonthsAndLeapYears) {
  EXPECT_EQ(*DaysSinceEpoch("1970-01-01"), 0);
  EXPECT_EQ(*DaysSinceEpoch("2024-03-01") - *DaysSinceEpoch("2024-02-28"), 2) << "2024 is a leap year";
  EXPECT_EQ(*DaysSinceEpoch("2100-03-01") - *DaysSinceEpoch("2100-02-28"), 1) << "2100 is not";
  EXPECT_DOUBLE_EQ(*DaysSinceEpoch("2026-07-01T18:00:00Z") - *DaysSinceEpoch("2026-07-01"), 0.75);
  EXPECT_DOUBLE_EQ(*DaysSinceEpoch("2026-07-01 06:00"), *DaysSinceEpoch("2026-07-01") + 0.25);
  EXPECT_FALSE(DaysSinceEpoch("2026-02-30"));
  EXPECT_FALSE(DaysSinceEpoch("2026-07-01T09:00:00+02:00")) << "an offset is refused, not ignored";
  EXPECT_FALSE(DaysSinceEpoch("01/07/2026"));
}

TEST(GrowthReport, APlantsSeriesIsDaysAfterSowingAndAGenotypePoolsItsPlants) {
  // Two plants of one genotype sown a week apart, each scanned weekly, as the export and the
  // registry give them.
  std::string csv = "scan,plant,genotype,date_utc,trait,value,unit\n";
  const std::vector<double> law = {8, 0.15, 30};
  int scan = 0;
  for (int plant = 0; plant < 2; ++plant)
    for (int week = 1; week <= 8; ++week) {
      const int das = 7 * week;  // days after sowing
      // Sown on 2026-05-01 (P0) and 2026-05-08 (P1), scanned das days later: the day of May
      // counted on into June and July (31 and 30 days).
      int month = 5, dom = 1 + 7 * plant + das;
      if (dom > 31) month = 6, dom -= 31;
      if (dom > 30) month = 7, dom -= 30;
      char date[32];
      std::snprintf(date, sizeof date, "2026-%02d-%02dT09:00:00Z", month, dom);
      csv += std::to_string(++scan) + ",P" + std::to_string(plant) + ",G1," + date + ",volume_l," +
             std::to_string(GrowthValue(GrowthModel::kLogistic, law, das + 0.375)) + ",l\n";
    }
  auto table = WidenTraits(*ParseDataTable("traits.csv", csv));
  ASSERT_TRUE(table) << table.error().message;
  auto registry = ParseDataTable("plants.csv", "id,genotype,sowing_date\nP0,G1,2026-05-01\nP1,G1,2026-05-08\n");
  ASSERT_TRUE(registry);
  auto joined = JoinOn(*table, *registry);
  ASSERT_TRUE(joined) << joined.error().message;

  GrowthRequest one{"volume_l", "P1", "", "days", GrowthModel::kLogistic};
  auto report = GrowthReport(*joined, one);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ((*report)["points"].size(), 8u);
  EXPECT_DOUBLE_EQ((*report)["points"][0]["x"].get<double>(), 7.375) << "days after sowing, at 09:00";
  EXPECT_NEAR((*report)["parameters"]["x0"]["estimate"].get<double>(), 30, 1e-4);
  for (const char* key : {"model", "parameters", "inflection_x", "phases"}) EXPECT_TRUE(report->contains(key)) << key;

  GrowthRequest both{"volume_l", "", "G1", "days", GrowthModel::kLogistic};
  auto pooled = GrowthReport(*joined, both);
  ASSERT_TRUE(pooled) << pooled.error().message;
  EXPECT_EQ((*pooled)["points"].size(), 16u);
  EXPECT_EQ((*pooled)["plants"].size(), 2u);
  EXPECT_NEAR((*pooled)["parameters"]["K"]["estimate"].get<double>(), 8, 1e-4);
  EXPECT_NEAR((*pooled)["parameter_spread"]["K"].get<double>(), 0, 1e-4) << "both plants follow the same law";

  // Without the registry there is no sowing date: days after the first scan, said so.
  auto unsown = GrowthReport(*table, one);
  ASSERT_TRUE(unsown);
  EXPECT_DOUBLE_EQ((*unsown)["points"][0]["x"].get<double>(), 0);
  EXPECT_NE((*unsown)["notes"].dump().find("days after their first scan"), std::string::npos);
  // A plant with no scans is named.
  GrowthRequest nothing{"volume_l", "P9", "", "days", GrowthModel::kLogistic};
  EXPECT_FALSE(GrowthReport(*joined, nothing));
  GrowthRequest gdd{"volume_l", "P1", "", "gdd", GrowthModel::kLogistic};
  auto no_gdd = GrowthReport(*joined, gdd);
  ASSERT_FALSE(no_gdd);
  EXPECT_NE(no_gdd.error().message.find("--x gdd needs thermal time"), std::string::npos);
}

TEST(Phyllochron, IsTheInverseSlopeOfHaunStageOnThermalTime) {
  // A wheat main stem: a leaf every 100 degree-days, Haun stage read with 0.1 leaf of noise at
  // eight weekly scans of 70-110 degree-days each. The slope's standard error is then about
  // 0.1 / (sd of gdd x sqrt 8) = 0.1 / (220 x 2.8) per degree-day, 1.7 % of the slope: over 20
  // seasons the phyllochron comes back within 5 % (3 standard errors) in at least 19, and its
  // delta-method standard error is 1-3 % of it.
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> week(70, 110);
  int within = 0;
  for (int season = 0; season < 20; ++season) {
    std::vector<double> gdd, haun;
    double g = 150;
    for (int scan = 0; scan < 8; ++scan, g += week(rng)) gdd.push_back(g), haun.push_back(g / 100 + noise(rng));
    auto f = FitPhyllochron(gdd, haun);
    ASSERT_TRUE(f) << f.error().message;
    within += std::fabs(f->phyllochron_cd / 100 - 1) <= 0.05;
    EXPECT_GT(f->phyllochron_std_error / f->phyllochron_cd, 0.005);
    EXPECT_LT(f->phyllochron_std_error / f->phyllochron_cd, 0.04);
  }
  EXPECT_GE(within, 19);
  EXPECT_FALSE(FitPhyllochron({100, 200}, {1, 2})) << "two scans";
  auto falling = FitPhyllochron({100, 200, 300}, {3, 2, 1});
  ASSERT_FALSE(falling);
  EXPECT_NE(falling.error().message.find("does not rise"), std::string::npos);
}

TEST(Phyllochron, ElongationIsLengthGainedPerDegreeDayLeafByLeaf) {
  const auto rates = LeafElongation({{2, 300, 0.02}, {1, 100, 0.05}, {1, 300, 0.09}, {2, 400, 0.05}, {1, 200, 0.08}});
  ASSERT_EQ(rates.size(), 3u);
  EXPECT_EQ(rates[0].rank, 1);
  EXPECT_NEAR(rates[0].rate_mm_per_cd, 0.3, 1e-12) << "30 mm in 100 degree-days";
  EXPECT_NEAR(rates[1].rate_mm_per_cd, 0.1, 1e-12);
  EXPECT_NEAR(rates[2].rate_mm_per_cd, 0.3, 1e-12);
  EXPECT_EQ(rates[2].rank, 2);
}

}  // namespace
}  // namespace phenorig::analysis
