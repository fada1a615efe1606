// A table of named columns read from CSV, as `phenorig export traits` writes it or a breeder
// keeps yields in a spreadsheet: a header line, then one row per line. A column is numeric when
// every filled cell parses as a finite number; empty, NA and NaN cells are missing (NaN). Text
// columns (plant ids, genotypes, stages) and numeric identifiers (`id`, `*_id`, `scan`, `plant`,
// `pot`, `replicate`, `block`, `line`) are carried beside a model, never fitted.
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
  bool IsIdentifier(size_t column) const;         // text, or numeric with an identifier's name
  // The rows whose `column` reads `value` (a stage, a genotype).
  DataTable Where(size_t column, std::string_view value) const;
  // "yield, voxel_volume_m3, ..." for messages.
  std::string ColumnList() const;
};

Result<DataTable> ParseDataTable(const std::string& name, std::string_view text);
// The same from cells already split (rows of the columns' width; a database's rows).
DataTable TableFromRows(const std::string& name, std::vector<std::string> columns, const std::vector<std::vector<std::string>>& rows);

// A long table (one row per scan and trait, with `trait` and `value` columns, as `phenorig
// export traits` writes it) made wide: one row per scan, one column per trait, the other
// identifying columns kept (unit and uncertainty columns are dropped: the trait names carry
// their units, and a value's uncertainty is not a key of its row). A
// table without those columns is returned as it is.
Result<DataTable> WidenTraits(const DataTable& long_table);

// Adds `other`'s columns to each row of `table` whose key matches a row of `other` (yields
// weighed by hand, the plant registry's sowing dates): the key is the plant's id under any of
// its names (plant, plant_id, id) on either side, else the first column both have. Rows without
// a match keep missing values there; a column both have keeps the table's values. One line when
// no key is shared or `other` repeats a key.
Result<DataTable> JoinOn(const DataTable& table, const DataTable& other);
Result<DataTable> ReadDataTable(const std::string& path);
// A traits table as the commands read one: the file (a long export widened), joined with each
// per-plant table in turn.
Result<DataTable> ReadTraitsTable(const std::string& path, const std::vector<std::string>& joins);

// A numeric column by name, or one line saying why it cannot be used: missing (with the
// columns there are), text (with the first cell that is not a number), constant when
// `must_vary`.
Result<size_t> NumericColumn(const DataTable& table, std::string_view column, bool must_vary);

}  // namespace phenorig::analysis
