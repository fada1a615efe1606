// A table of named columns read from CSV, as `phenorig export traits` writes it or a breeder
// keeps yields in a spreadsheet: a header line, then one row per line. A column is numeric when
// every filled cell parses as a finite number; empty, NA and NaN cells are missing (NaN). Text
// columns (plant ids, genotypes, stages) and numeric identifiers (`id`, `*_id`) are carried
// beside a model, never fitted.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "util/result.hpp"

namespace phenorig::analysis {

struct DataTable {
  std::string name;                               // the file, for messages
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> cells;    // per column, per row, as written
  std::vector<bool> numeric;                      // per column
  std::vector<std::vector<double>> values;        // per column, per row; NaN where missing or text
  std::vector<size_t> line;                       // per row, its line in the file

  size_t rows() const { return line.size(); }
  int Find(std::string_view column) const;        // -1 when there is no such column
  bool IsIdentifier(size_t column) const;         // text, or numeric named id / *_id
  // The rows whose `column` reads `value` (a stage, a genotype).
  DataTable Where(size_t column, std::string_view value) const;
  // "yield, voxel_volume_m3, ..." for messages.
  std::string ColumnList() const;
};

Result<DataTable> ParseDataTable(const std::string& name, std::string_view text);
Result<DataTable> ReadDataTable(const std::string& path);

// A numeric column by name, or one line saying why it cannot be used: missing (with the
// columns there are), text (with the first cell that is not a number), constant when
// `must_vary`.
Result<size_t> NumericColumn(const DataTable& table, std::string_view column, bool must_vary);

}  // namespace phenorig::analysis
