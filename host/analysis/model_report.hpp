// The models' reports, for `phenorig model` and phenorigd alike: stepwise selection of a
// response's predictors and one response on one trait in five forms, each as JSON (the fixed keys:
// response, n, selected, coefficients, r2, adj_r2, rmse, mae, aic, loocv, steps) and as CSV, with
// notes on what was left out. Rows with a missing value in a used column are left out and counted;
// identifiers (plant, genotype, ...) are carried beside the predictions, never fitted.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "data_table.hpp"
#include "util/result.hpp"

namespace phenorig::analysis {

struct ModelOutput {
  nlohmann::ordered_json json;
  std::string csv;
};

struct StepwiseRequest {
  std::string response, method = "both", criterion = "p";  // forward|backward|both, p|aic
  std::vector<std::string> predictors;                      // empty: every numeric column but identifiers
  double enter = 0.05, remove = 0.10;
  std::string stage;                                         // only echoed; narrow the table with ForStage
};

struct FitRequest {
  std::string x, y, form = "all", group;  // form: one of kCurveFormNames or all
  double outlier_threshold = 2.0;
};

// The rows whose 'stage' column reads `stage`; the table itself when stage is empty.
Result<DataTable> ForStage(const DataTable& table, const std::string& stage);
Result<ModelOutput> StepwiseReport(const DataTable& table, const StepwiseRequest& request);
Result<ModelOutput> FitReport(const DataTable& table, const FitRequest& request);

}  // namespace phenorig::analysis
