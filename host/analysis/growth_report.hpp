// A trait's growth over the weekly scans, per plant or per genotype, from a traits table (the
// long export widened, joined with the plant registry for sowing dates): the series each plant
// makes, its fitted curve, and for a genotype the curve of all its plants' points together
// (its mean curve) with the spread of the plants' own parameters. The report `phenorig growth`
// prints and GET /api/growth serves.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "data_table.hpp"
#include "growth_curve.hpp"

namespace phenorig::analysis {

struct GrowthRequest {
  std::string trait;
  std::string plant;     // one plant, or
  std::string genotype;  // every plant of a genotype
  std::string x = "days";  // days (after sowing) or gdd (a 'gdd' column of thermal time)
  GrowthModel model = GrowthModel::kLogistic;
};

struct GrowthPoint {
  std::string plant, genotype;
  double x = 0, y = 0;
};

// The points asked for, in x order per plant; notes say what was assumed (no sowing date: days
// after the first scan). One line when a needed column is missing or nothing matches.
Result<std::vector<GrowthPoint>> GrowthSeries(const DataTable& table, const GrowthRequest& request, std::vector<std::string>& notes);

// Keys: trait, x, model, plant or genotype, n, parameters {name: {estimate, std_error, ci_low,
// ci_high}}, inflection_x, inflection_y, max_rate, phases [{phase, from, to, increment}], rmse,
// r2, points [{plant, x, y}]; a genotype adds plants [{plant, n, parameters... or error}] and
// parameter_spread {name: standard deviation over its plants}. A series too short to fit keeps
// its points and says why under "error".
Result<nlohmann::ordered_json> GrowthReport(const DataTable& table, const GrowthRequest& request);

}  // namespace phenorig::analysis
