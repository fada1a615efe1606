// How far a trait can be trusted from repeated scans of the same plants (the operator lifts and
// replaces each plant between turns): the intraclass correlation for two-way random effects,
// absolute agreement, single measurement (ICC(2,1) of Shrout and Fleiss 1979; ICC(A,1) of McGraw
// and Wong 1996) with its 95 % confidence interval, the within-plant coefficient of variation,
// the standard error of measurement and the smallest detectable change (1.96 sqrt(2) SEM): a
// change between two scans below it is within the rig's own noise.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "data_table.hpp"
#include "util/result.hpp"

namespace phenorig::analysis {

struct Repeatability {
  size_t plants = 0, repeats = 0;
  double icc = 0, ci_low = 0, ci_high = 0;
  double cv = 0;    // within-plant standard deviation over the grand mean
  double sem = 0;   // in the trait's unit: the spread of one scan about the plant's true value
  double sdc = 0;   // smallest detectable change, 95 %
  double ms_plants = 0, ms_repeats = 0, ms_error = 0;
};

// values[i][j]: plant i, repeat j; every plant with the same number of repeats (2 or more), at
// least 2 plants.
Result<Repeatability> MeasureRepeatability(const std::vector<std::vector<double>>& values);

// From a traits table (one row per scan: plant, date_utc and the traits): a plant's repeats are
// its scans on one day (its day with the most); each trait takes the plants with at least two
// and their first k scans, k the fewest any of them has. `traits` empty: every numeric trait;
// `plants` empty: every plant. Keys per trait: plants, repeats, icc, ci_low, ci_high, cv, sem,
// sdc, or error.
Result<nlohmann::ordered_json> RepeatabilityReport(const DataTable& table, const std::vector<std::string>& traits,
                                                   const std::vector<std::string>& plants);

}  // namespace phenorig::analysis
