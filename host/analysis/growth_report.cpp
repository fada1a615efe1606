#include "growth_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "calendar.hpp"

namespace phenorig::analysis {

namespace {

using nlohmann::ordered_json;

int FirstColumn(const DataTable& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const int c = t.Find(n); c >= 0) return c;
  return -1;
}

ordered_json FitJson(const GrowthFit& f) {
  ordered_json j;
  j["model"] = kGrowthModelNames[static_cast<int>(f.model)];
  j["n"] = f.n;
  ordered_json p = ordered_json::object();
  for (const GrowthParameter& q : f.parameters)
    p[q.name] = {{"estimate", q.estimate}, {"std_error", q.std_error}, {"ci_low", q.ci_low}, {"ci_high", q.ci_high}};
  j["parameters"] = p;
  j["inflection_x"] = f.inflection_x;
  j["inflection_y"] = f.inflection_y;
  j["max_rate"] = f.max_rate;
  ordered_json phases = ordered_json::array();
  for (const GrowthPhase& ph : f.phases) phases.push_back({{"phase", ph.name}, {"from", ph.from}, {"to", ph.to}, {"increment", ph.increment}});
  j["phases"] = phases;
  j["rmse"] = f.rmse;
  j["r2"] = f.r2;
  return j;
}

ordered_json Fitted(const std::vector<GrowthPoint>& points, GrowthModel model, std::vector<double>* parameters) {
  std::vector<double> x, y;
  for (const GrowthPoint& p : points) x.push_back(p.x), y.push_back(p.y);
  auto fit = FitGrowth(x, y, model);
  ordered_json j;
  if (!fit) {
    j["model"] = kGrowthModelNames[static_cast<int>(model)];
    j["n"] = points.size();
    j["error"] = fit.error().message;
    return j;
  }
  if (parameters)
    for (const GrowthParameter& q : fit->parameters) parameters->push_back(q.estimate);
  return FitJson(*fit);
}

}  // namespace

Result<std::vector<GrowthPoint>> GrowthSeries(const DataTable& t, const GrowthRequest& r, std::vector<std::string>& notes) {
  const int plant = FirstColumn(t, {"plant", "plant_id"});
  if (plant < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": no 'plant' (or 'plant_id') column (columns: " + t.ColumnList() + ")");
  auto trait = NumericColumn(t, r.trait, false);
  if (!trait) return tl::unexpected(trait.error());
  const int genotype = t.Find("genotype");
  if (!r.genotype.empty() && genotype < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": no 'genotype' column to select by");
  int x_column = -1, date = -1, sowing = -1;
  if (r.x == "gdd") {
    x_column = FirstColumn(t, {"gdd", "thermal_time"});
    if (x_column < 0)
      return Fail(ErrorCode::kInvalidArgument, t.name + ": --x gdd needs thermal time (a 'gdd' column, from the rig's temperature "
                                                        "log or a weather logger); use --x days");
  } else {
    date = FirstColumn(t, {"date_utc", "date"});
    if (date < 0) return Fail(ErrorCode::kInvalidArgument, t.name + ": no 'date_utc' (or 'date') column for days after sowing");
    sowing = t.Find("sowing_date");
  }
  std::map<std::string, std::vector<GrowthPoint>> by_plant;
  std::map<std::string, double> first_unsown;  // a plant with no sowing date: the day of its first scan
  for (size_t row = 0; row < t.rows(); ++row) {
    const std::string& id = t.cells[plant][row];
    if (!r.plant.empty() && id != r.plant) continue;
    const std::string g = genotype >= 0 ? t.cells[genotype][row] : "";
    if (!r.genotype.empty() && g != r.genotype) continue;
    const double y = t.values[*trait][row];
    if (std::isnan(y)) continue;
    GrowthPoint p{id, g, 0, y};
    if (x_column >= 0) {
      if (!t.numeric[x_column] || std::isnan(t.values[x_column][row])) continue;
      p.x = t.values[x_column][row];
    } else {
      const auto day = DaysSinceEpoch(t.cells[date][row]);
      if (!day)
        return Fail(ErrorCode::kInvalidArgument, t.name + ":" + std::to_string(t.line[row]) + ": '" + t.cells[date][row] + "' is not a date");
      const auto sown = sowing >= 0 ? DaysSinceEpoch(t.cells[sowing][row]) : std::nullopt;
      p.x = *day - (sown ? *sown : 0);
      if (!sown) {
        auto [it, fresh] = first_unsown.emplace(id, *day);
        if (!fresh) it->second = std::min(it->second, *day);
      }
    }
    by_plant[id].push_back(p);
  }
  std::vector<GrowthPoint> out;
  for (auto& [id, points] : by_plant) {
    if (const auto it = first_unsown.find(id); it != first_unsown.end())
      for (GrowthPoint& p : points) p.x -= it->second;
    std::sort(points.begin(), points.end(), [](const GrowthPoint& a, const GrowthPoint& b) { return a.x < b.x; });
    out.insert(out.end(), points.begin(), points.end());
  }
  const bool unsown = !first_unsown.empty();
  if (unsown) notes.push_back("no sowing date for some plants: their x is days after their first scan");
  if (out.empty() && x_column >= 0)
    return Fail(ErrorCode::kInvalidArgument, t.name + ": no scan" + (r.plant.empty() ? "" : " of plant " + r.plant) +
                                                 " has its thermal time: the temperature log is empty, or has gaps, between sowing "
                                                 "and the scans");
  if (out.empty())
    return Fail(ErrorCode::kInvalidArgument, t.name + ": no value of '" + r.trait + "'" +
                                                 (r.plant.empty() ? "" : " for plant " + r.plant) +
                                                 (r.genotype.empty() ? "" : " for genotype " + r.genotype));
  return out;
}

Result<ordered_json> GrowthReport(const DataTable& table, const GrowthRequest& r) {
  std::vector<std::string> notes;
  auto series = GrowthSeries(table, r, notes);
  if (!series) return tl::unexpected(series.error());
  std::vector<double> unused;
  ordered_json j;
  j["trait"] = r.trait;
  j["x"] = r.x;
  if (!r.plant.empty()) j["plant"] = r.plant;
  if (!r.genotype.empty()) j["genotype"] = r.genotype;
  ordered_json fit = Fitted(*series, r.model, nullptr);
  for (auto& [k, v] : fit.items()) j[k] = v;
  ordered_json points = ordered_json::array();
  for (const GrowthPoint& p : *series) points.push_back({{"plant", p.plant}, {"x", p.x}, {"y", p.y}});
  j["points"] = points;
  if (r.plant.empty()) {
    // Each plant's own curve, and the spread of their parameters.
    std::map<std::string, std::vector<GrowthPoint>> by_plant;
    for (const GrowthPoint& p : *series) by_plant[p.plant].push_back(p);
    ordered_json plants = ordered_json::array();
    std::vector<std::vector<double>> parameters;
    for (const auto& [id, points_of] : by_plant) {
      std::vector<double> p;
      ordered_json one = Fitted(points_of, r.model, &p);
      one["plant"] = id;
      plants.push_back(one);
      if (!p.empty()) parameters.push_back(p);
    }
    j["plants"] = plants;
    ordered_json spread = ordered_json::object();
    if (parameters.size() >= 2 && j.contains("parameters")) {
      size_t k = 0;
      for (auto& [name, value] : j["parameters"].items()) {
        double mean = 0, ss = 0;
        for (const auto& p : parameters) mean += p[k];
        mean /= static_cast<double>(parameters.size());
        for (const auto& p : parameters) ss += (p[k] - mean) * (p[k] - mean);
        spread[name] = std::sqrt(ss / static_cast<double>(parameters.size() - 1));
        ++k;
      }
    }
    j["parameter_spread"] = spread;
  }
  j["notes"] = notes;
  return j;
}

}  // namespace phenorig::analysis
