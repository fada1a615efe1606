// Regression models on traits tables: least squares against answers known in closed form,
// leave-one-out from the hat matrix against refitting, stepwise selection on data whose true
// model is known, the curve forms on exact curves, and one line for each bad table. (The peer
// test tests/peers/statsmodels_test.py checks the same numbers against statsmodels to 1e-8.)
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "analysis/curve_forms.hpp"
#include "analysis/data_table.hpp"
#include "analysis/linear_model.hpp"
#include "analysis/stepwise.hpp"

namespace phenorig::analysis {
namespace {

TEST(LinearModel, NoiseFreeDataGiveTheCoefficientsExactly) {
  Eigen::MatrixXd x(6, 2);
  Eigen::VectorXd y(6);
  for (int i = 0; i < 6; ++i) {
    x(i, 0) = i;
    x(i, 1) = (i * i) % 5;
    y(i) = 2 + 3 * x(i, 0) - x(i, 1);
  }
  auto f = FitLinear(x, y, {"a", "b"});
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_NEAR(f->coefficients[0].estimate, 2, 1e-10);
  EXPECT_NEAR(f->coefficients[1].estimate, 3, 1e-10);
  EXPECT_NEAR(f->coefficients[2].estimate, -1, 1e-10);
  EXPECT_EQ(f->coefficients[0].name, "intercept");
  EXPECT_NEAR(f->r2, 1, 1e-12);
}

TEST(LinearModel, SimpleRegressionMatchesItsClosedForm) {
  // y on x: b = Sxy / Sxx, se(b) = s / sqrt(Sxx), s^2 = SSE / (n - 2); AIC = n ln(2 pi SSE/n) + n + 4.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.3);
  const int n = 25;
  Eigen::MatrixXd x(n, 1);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) x(i, 0) = 0.1 * i, y(i) = 1 + 0.5 * x(i, 0) + noise(rng);
  const double mx = x.col(0).mean(), my = y.mean();
  double sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) sxx += (x(i, 0) - mx) * (x(i, 0) - mx), sxy += (x(i, 0) - mx) * (y(i) - my);
  const double b = sxy / sxx, a = my - b * mx;
  double sse = 0;
  for (int i = 0; i < n; ++i) sse += std::pow(y(i) - a - b * x(i, 0), 2);
  auto f = FitLinear(x, y, {"x"});
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->coefficients[1].estimate, b, 1e-12);
  EXPECT_NEAR(f->coefficients[0].estimate, a, 1e-12);
  EXPECT_NEAR(f->coefficients[1].std_error, std::sqrt(sse / (n - 2) / sxx), 1e-12);
  EXPECT_NEAR(f->aic, n * std::log(2 * M_PI * sse / n) + n + 4, 1e-9);
  EXPECT_NEAR(f->rmse, std::sqrt(sse / n), 1e-12);
  // The slope's p value and the regression's F test are the same test with one predictor.
  EXPECT_NEAR(f->coefficients[1].p, f->f_p, 1e-12);
}

TEST(LinearModel, LeaveOneOutFromTheHatMatrixEqualsRefitting) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  const int n = 20;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) x(i, 0) = g(rng), x(i, 1) = g(rng), y(i) = 1 + x(i, 0) + 0.5 * x(i, 1) + g(rng);
  auto f = FitLinear(x, y, {"a", "b"});
  ASSERT_TRUE(f);
  for (int i = 0; i < n; ++i) {
    Eigen::MatrixXd xi(n - 1, 2);
    Eigen::VectorXd yi(n - 1);
    for (int r = 0, k = 0; r < n; ++r)
      if (r != i) xi.row(k) = x.row(r), yi(k++) = y(r);
    auto fi = FitLinear(xi, yi, {"a", "b"});
    ASSERT_TRUE(fi);
    const double predicted = fi->coefficients[0].estimate + fi->coefficients[1].estimate * x(i, 0) + fi->coefficients[2].estimate * x(i, 1);
    EXPECT_NEAR(f->loocv.predicted[i], predicted, 1e-10) << "row " << i;
  }
}

TEST(LinearModel, CollinearPredictorsAndTooFewRowsAreNamed) {
  Eigen::MatrixXd x(5, 2);
  Eigen::VectorXd y(5);
  for (int i = 0; i < 5; ++i) x(i, 0) = i, x(i, 1) = 2 * i + 1, y(i) = i * i;
  auto collinear = FitLinear(x, y, {"height", "twice_height"});
  ASSERT_FALSE(collinear);
  EXPECT_NE(collinear.error().message.find("'twice_height' is a linear combination"), std::string::npos) << collinear.error().message;
  auto few = FitLinear(x.topRows(3), y.head(3), {"height", "twice_height"});
  ASSERT_FALSE(few);
  EXPECT_NE(few.error().message.find("3 rows for 3 coefficients"), std::string::npos) << few.error().message;
}

// A season of n plants: yield = 5 + 2 a + 1 b + noise(1), with four candidates unrelated to it.
void Season(std::mt19937& rng, int n, Eigen::MatrixXd& x, Eigen::VectorXd& y) {
  std::normal_distribution<double> g(0, 1);
  x.resize(n, 6);
  y.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 6; ++c) x(i, c) = g(rng);
    y(i) = 5 + 2 * x(i, 0) + 1 * x(i, 1) + g(rng);
  }
}

TEST(Stepwise, RecoversTheTrueModel) {
  // Over 40 seasons of 40 plants: the true predictors (effects of 2 and 1 standard deviations of
  // the noise: t near 12 and 6, so never missed) are selected every time. A candidate with no
  // effect enters at p < 0.05, so with four of them forward selection keeps the exact model in
  // about 0.95^4 = 81 % of seasons (32 of 40, standard deviation 2.5); backward elimination
  // keeps a null one while p < 0.10, so in about 0.90^4 = 66 % (26 of 40, sd 3). The floors are
  // three standard deviations below.
  const std::vector<std::string> names = {"a", "b", "n1", "n2", "n3", "n4"};
  for (auto method : {StepwiseOptions::Method::kForward, StepwiseOptions::Method::kBoth, StepwiseOptions::Method::kBackward}) {
    std::mt19937 rng(2024);
    int exact = 0;
    for (int season = 0; season < 40; ++season) {
      Eigen::MatrixXd x;
      Eigen::VectorXd y;
      Season(rng, 40, x, y);
      StepwiseOptions o;
      o.method = method;
      auto r = Stepwise(x, y, names, o);
      ASSERT_TRUE(r) << r.error().message;
      const std::set<std::string> chosen(r->selected.begin(), r->selected.end());
      EXPECT_TRUE(chosen.count("a") && chosen.count("b")) << "season " << season;
      exact += chosen == std::set<std::string>{"a", "b"};
    }
    EXPECT_GE(exact, method == StepwiseOptions::Method::kBackward ? 17 : 24) << "method " << static_cast<int>(method);
  }
}

TEST(Stepwise, ForwardEntersTheStrongestFirstAndRecordsEachStep) {
  std::mt19937 rng(5);
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  Season(rng, 60, x, y);
  StepwiseOptions o;
  o.method = StepwiseOptions::Method::kForward;
  auto r = Stepwise(x, y, {"a", "b", "n1", "n2", "n3", "n4"}, o);
  ASSERT_TRUE(r);
  ASSERT_GE(r->steps.size(), 2u);
  EXPECT_EQ(r->steps[0].variable, "a");
  EXPECT_EQ(r->steps[1].variable, "b");
  EXPECT_EQ(r->steps[0].action, "enter");
  EXPECT_LT(r->steps[1].aic, r->steps[0].aic);
  EXPECT_GT(r->steps[1].r2, r->steps[0].r2);
  // By AIC too.
  o.criterion = StepwiseOptions::Criterion::kAic;
  auto by_aic = Stepwise(x, y, {"a", "b", "n1", "n2", "n3", "n4"}, o);
  ASSERT_TRUE(by_aic);
  EXPECT_EQ(by_aic->steps[0].variable, "a");
}

TEST(Stepwise, ThresholdsThatCouldCycleAreRefused) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 2);
  Eigen::VectorXd y = Eigen::VectorXd::Random(10);
  StepwiseOptions o;
  o.enter = 0.2;
  o.remove = 0.1;
  auto r = Stepwise(x, y, {"a", "b"}, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("0 < enter <= remove < 1"), std::string::npos);
}

TEST(CurveForms, ExactCurvesAreFoundInTheirOwnForm) {
  // Five exact curves: each form fits its own with R^2 = 1 and parameters to 1e-9, and the
  // leave-one-out error is nil.
  std::vector<double> x;
  for (int i = 1; i <= 12; ++i) x.push_back(0.02 * i);
  struct Case {
    CurveForm form;
    double a, b, c;
  };
  for (const Case& k : {Case{CurveForm::kLinear, 1.5, 4, 0}, Case{CurveForm::kPower, 3, 0.6, 0}, Case{CurveForm::kExponential, 0.5, 7, 0},
                        Case{CurveForm::kPoly2, 1, -2, 30}, Case{CurveForm::kLog, 2, 0.7, 0}}) {
    std::vector<double> y;
    for (double v : x) {
      switch (k.form) {
        case CurveForm::kLinear: y.push_back(k.a + k.b * v); break;
        case CurveForm::kPower: y.push_back(k.a * std::pow(v, k.b)); break;
        case CurveForm::kExponential: y.push_back(k.a * std::exp(k.b * v)); break;
        case CurveForm::kPoly2: y.push_back(k.a + k.b * v + k.c * v * v); break;
        case CurveForm::kLog: y.push_back(k.a + k.b * std::log(v)); break;
      }
    }
    auto f = FitCurve(x, y, k.form, "cr", "agb");
    ASSERT_TRUE(f) << f.error().message;
    const char* name = kCurveFormNames[static_cast<int>(k.form)];
    EXPECT_NEAR(f->a, k.a, 1e-9) << name;
    EXPECT_NEAR(f->b, k.b, 1e-9) << name;
    EXPECT_NEAR(f->c, k.c, 1e-7) << name;
    EXPECT_NEAR(f->r2, 1, 1e-12) << name;
    EXPECT_NEAR(f->loocv.rmse, 0, 1e-9) << name;
  }
}

TEST(CurveForms, APointOutsideTheFormsDomainIsNamed) {
  auto f = FitCurve({0.1, 0.0, 0.3, 0.4}, {1, 2, 3, 4}, CurveForm::kPower, "canopy_roughness", "agb");
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("row 2: canopy_roughness = 0.000000 is not above 0"), std::string::npos) << f.error().message;
}

TEST(CurveForms, AnOutlierIsListedByItsStandardisedResidual) {
  std::vector<double> x, y;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 0.05);
  for (int i = 0; i < 30; ++i) x.push_back(i), y.push_back(1 + 0.1 * i + g(rng));
  y[17] += 1.0;  // 20 noise deviations off the line
  auto f = FitCurve(x, y, CurveForm::kLinear, "x", "y");
  ASSERT_TRUE(f);
  ASSERT_FALSE(f->outliers.empty());
  EXPECT_EQ(f->outliers[0].row, 17u);
}

TEST(DataTable, ColumnsAreNumericOrCarriedAndBadCellsAreNamed) {
  auto t = ParseDataTable("traits.csv",
                          "plant_id,genotype,yield,volume,flat,note\n"
                          "P1,W82,10.5,0.01,3,\n"
                          "P2,W82,NA,0.02,3,ok\n"
                          "P3,\"A, B\",12,0.03,3,\n");
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rows(), 3u);
  EXPECT_TRUE(t->IsIdentifier(0));
  EXPECT_TRUE(t->IsIdentifier(1));
  EXPECT_FALSE(t->IsIdentifier(2));
  EXPECT_TRUE(std::isnan(t->values[2][1])) << "NA is missing";
  EXPECT_EQ(t->cells[1][2], "A, B");
  auto constant = NumericColumn(*t, "flat", true);
  ASSERT_FALSE(constant);
  EXPECT_NE(constant.error().message.find("'flat' is constant"), std::string::npos);
  auto missing = NumericColumn(*t, "biomass", true);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no column 'biomass' (columns: plant_id, genotype, yield"), std::string::npos);
  auto text = NumericColumn(*t, "genotype", true);
  ASSERT_FALSE(text);
  EXPECT_NE(text.error().message.find("traits.csv:2: column 'genotype' holds 'W82', not a number"), std::string::npos)
      << text.error().message;

  auto short_row = ParseDataTable("traits.csv", "a,b\n1,2\n3\n");
  ASSERT_FALSE(short_row);
  EXPECT_EQ(short_row.error().message, "traits.csv:3: 1 fields where the header has 2");
  auto twice = ParseDataTable("traits.csv", "a,a\n1,2\n");
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("column 'a' appears twice"), std::string::npos);
}

TEST(DataTable, AnExportedLongTableIsWidenedAndJoinedWithHandMeasuredYields) {
  auto exported = ParseDataTable("traits.csv",
                                 "scan,plant,genotype,date_utc,trait,value,unit,uncertainty,uncertainty_source\n"
                                 "1,P1,W82,2026-07-01,plant_height_m,0.41,m,0.004,repeatability\n"
                                 "1,P1,W82,2026-07-01,convex_hull_volume_m3,0.012,m3,0.0002,bootstrap\n"
                                 "2,P2,W82,2026-07-01,plant_height_m,0.38,m,0.004,repeatability\n"
                                 "2,P2,W82,2026-07-01,convex_hull_volume_m3,0.010,m3,,\n");
  ASSERT_TRUE(exported);
  auto wide = WidenTraits(*exported);
  ASSERT_TRUE(wide) << wide.error().message;
  ASSERT_EQ(wide->rows(), 2u) << "each value's uncertainty is not a key of its scan's row";
  EXPECT_EQ(wide->ColumnList(), "scan, plant, genotype, date_utc, plant_height_m, convex_hull_volume_m3");
  EXPECT_DOUBLE_EQ(wide->values[wide->Find("convex_hull_volume_m3")][1], 0.010);
  auto yields = ParseDataTable("yields.csv", "plant,yield\nP2,31.5\nP1,40\n");
  ASSERT_TRUE(yields);
  auto joined = JoinOn(*wide, *yields);
  ASSERT_TRUE(joined) << joined.error().message;
  EXPECT_DOUBLE_EQ(joined->values[joined->Find("yield")][0], 40);
  EXPECT_DOUBLE_EQ(joined->values[joined->Find("yield")][1], 31.5);

  auto twice = ParseDataTable("yields.csv", "plant,yield\nP1,1\nP1,2\n");
  ASSERT_TRUE(twice);
  auto bad = JoinOn(*wide, *twice);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "yields.csv:3: plant 'P1' a second time: each must be once to join on");
  auto unrelated = ParseDataTable("other.csv", "pot,yield\n1,2\n");
  ASSERT_TRUE(unrelated);
  EXPECT_FALSE(JoinOn(*wide, *unrelated));
}

}  // namespace
}  // namespace phenorig::analysis
