#include "repeatability.hpp"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <cmath>
#include <map>

namespace phenorig::analysis {

Result<Repeatability> MeasureRepeatability(const std::vector<std::vector<double>>& v) {
  const size_t n = v.size();
  if (n < 2) return Fail(ErrorCode::kInvalidArgument, std::to_string(n) + " plant(s) scanned repeatedly: repeatability needs at least 2");
  const size_t k = v[0].size();
  if (k < 2) return Fail(ErrorCode::kInvalidArgument, "each plant needs at least 2 repeated scans");
  for (size_t i = 0; i < n; ++i)
    if (v[i].size() != k)
      return Fail(ErrorCode::kInvalidArgument, "plant " + std::to_string(i + 1) + " has " + std::to_string(v[i].size()) +
                                                   " repeats where the first has " + std::to_string(k) + ": the design must be balanced");
  const double nd = static_cast<double>(n), kd = static_cast<double>(k);
  double grand = 0;
  std::vector<double> row(n, 0), col(k, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < k; ++j) grand += v[i][j], row[i] += v[i][j] / kd, col[j] += v[i][j] / nd;
  grand /= nd * kd;
  double ss_rows = 0, ss_cols = 0, ss_total = 0;
  for (size_t i = 0; i < n; ++i) ss_rows += kd * (row[i] - grand) * (row[i] - grand);
  for (size_t j = 0; j < k; ++j) ss_cols += nd * (col[j] - grand) * (col[j] - grand);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < k; ++j) ss_total += (v[i][j] - grand) * (v[i][j] - grand);
  const double ss_error = ss_total - ss_rows - ss_cols;
  Repeatability r;
  r.plants = n;
  r.repeats = k;
  r.ms_plants = ss_rows / (nd - 1);
  r.ms_repeats = ss_cols / (kd - 1);
  r.ms_error = ss_error / ((nd - 1) * (kd - 1));
  const double msr = r.ms_plants, msc = r.ms_repeats, mse = r.ms_error;
  const double denominator = msr + (kd - 1) * mse + kd * (msc - mse) / nd;
  if (!(denominator > 0)) return Fail(ErrorCode::kInvalidArgument, "every value is the same: nothing to tell plants apart by");
  r.icc = (msr - mse) / denominator;
  // Shrout and Fleiss (1979): the interval's degrees of freedom by Satterthwaite's approximation.
  const double icc = r.icc, fj = mse > 0 ? msc / mse : 1;
  const double a = kd * icc * fj + nd * (1 + (kd - 1) * icc) - kd * icc;
  const double vn = (kd - 1) * (nd - 1) * a * a;
  const double vd = (nd - 1) * kd * kd * icc * icc * fj * fj + std::pow(nd * (1 + (kd - 1) * icc) - kd * icc, 2);
  const double df = vd > 0 ? vn / vd : (nd - 1) * (kd - 1);
  const double f_low = boost::math::quantile(boost::math::complement(boost::math::fisher_f(nd - 1, df), 0.025));
  const double f_high = boost::math::quantile(boost::math::complement(boost::math::fisher_f(df, nd - 1), 0.025));
  r.ci_low = nd * (msr - f_low * mse) / (f_low * (kd * msc + (kd * nd - kd - nd) * mse) + nd * msr);
  r.ci_high = nd * (f_high * msr - mse) / (kd * msc + (kd * nd - kd - nd) * mse + nd * f_high * msr);
  // Within-plant spread (the repeats' pooled variance) against the mean; SEM of one scan in
  // absolute agreement: the repeat-to-repeat and residual variances together.
  double within = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < k; ++j) within += (v[i][j] - row[i]) * (v[i][j] - row[i]);
  within /= nd * (kd - 1);
  r.cv = grand != 0 ? std::sqrt(within) / std::fabs(grand) : NAN;
  r.sem = std::sqrt(std::max(0.0, mse + std::max(0.0, msc - mse) / nd));
  r.sdc = 1.96 * std::sqrt(2.0) * r.sem;
  return r;
}

Result<nlohmann::ordered_json> RepeatabilityReport(const DataTable& t, const std::vector<std::string>& traits,
                                                   const std::vector<std::string>& plants) {
  int plant = t.Find("plant");
  if (plant < 0) plant = t.Find("plant_id");
  int date = t.Find("date_utc");
  if (date < 0) date = t.Find("date");
  if (plant < 0 || date < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": a plant and a date_utc column are needed (columns: " + t.ColumnList() + ")");
  // Each plant's rows on its day with the most scans.
  std::map<std::string, std::map<std::string, std::vector<size_t>>> by_day;
  for (size_t r = 0; r < t.rows(); ++r) {
    const std::string& id = t.cells[plant][r];
    if (!plants.empty() && std::find(plants.begin(), plants.end(), id) == plants.end()) continue;
    by_day[id][t.cells[date][r].substr(0, 10)].push_back(r);
  }
  std::map<std::string, std::vector<size_t>> repeats;
  for (const auto& [id, days] : by_day) {
    const auto most = std::max_element(days.begin(), days.end(), [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
    if (most->second.size() >= 2) repeats[id] = most->second;
  }
  std::vector<size_t> columns;
  if (traits.empty()) {
    for (size_t c = 0; c < t.columns.size(); ++c)
      if (t.numeric[c] && !t.IsIdentifier(c) && t.columns[c] != "gdd") columns.push_back(c);
  } else {
    for (const std::string& name : traits) {
      auto c = NumericColumn(t, name, false);
      if (!c) return tl::unexpected(c.error());
      columns.push_back(*c);
    }
  }
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (size_t c : columns) {
    std::vector<std::vector<double>> values;
    for (const auto& [id, rows] : repeats) {
      std::vector<double> v;
      for (size_t r : rows)
        if (!std::isnan(t.values[c][r])) v.push_back(t.values[c][r]);
      if (v.size() >= 2) values.push_back(v);
    }
    size_t k = SIZE_MAX;
    for (const auto& v : values) k = std::min(k, v.size());
    for (auto& v : values) v.resize(std::min(k, v.size()));
    auto r = MeasureRepeatability(values);
    if (!r) {
      out[t.columns[c]] = {{"plants", values.size()}, {"error", r.error().message}};
      continue;
    }
    out[t.columns[c]] = {{"plants", r->plants}, {"repeats", r->repeats}, {"icc", r->icc}, {"ci_low", r->ci_low}, {"ci_high", r->ci_high},
                         {"cv", r->cv}, {"sem", r->sem}, {"sdc", r->sdc}};
  }
  return out;
}

}  // namespace phenorig::analysis
