#include "data_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "util/csv_line.hpp"
#include "util/printable.hpp"

namespace phenorig::analysis {

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

bool IsMissing(std::string_view cell) { return cell.empty() || cell == "NA" || cell == "NaN" || cell == "nan" || cell == "-"; }

bool ParseNumber(std::string_view cell, double& v) {
  if (!cell.empty() && cell[0] == '+') cell.remove_prefix(1);
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return ec == std::errc() && end == cell.data() + cell.size() && std::isfinite(v);
}

}  // namespace

namespace {

// Numeric typing of every column again, after rows or columns changed.
void Retype(DataTable& t) {
  t.numeric.assign(t.columns.size(), true);
  t.values.assign(t.columns.size(), std::vector<double>(t.rows(), kMissing));
  for (size_t c = 0; c < t.columns.size(); ++c) {
    bool any = false;
    for (size_t r = 0; r < t.rows() && t.numeric[c]; ++r) {
      if (IsMissing(t.cells[c][r])) continue;
      double v = 0;
      if (!ParseNumber(t.cells[c][r], v)) t.numeric[c] = false;
      else t.values[c][r] = v, any = true;
    }
    if (!any) t.numeric[c] = false;  // an empty column is nothing to fit
    if (!t.numeric[c]) std::fill(t.values[c].begin(), t.values[c].end(), kMissing);
  }
}

}  // namespace

int DataTable::Find(std::string_view column) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == column) return static_cast<int>(c);
  return -1;
}

bool DataTable::IsIdentifier(size_t c) const {
  const std::string& n = columns[c];
  static const std::set<std::string> kNames = {"id", "scan", "plant", "pot", "replicate", "block", "line"};
  return !numeric[c] || kNames.count(n) > 0 || (n.size() > 3 && n.compare(n.size() - 3, 3, "_id") == 0);
}

DataTable DataTable::Where(size_t column, std::string_view value) const {
  DataTable out = *this;
  for (auto& c : out.cells) c.clear();
  for (auto& v : out.values) v.clear();
  out.line.clear();
  for (size_t r = 0; r < rows(); ++r) {
    if (cells[column][r] != value) continue;
    for (size_t c = 0; c < columns.size(); ++c) out.cells[c].push_back(cells[c][r]), out.values[c].push_back(values[c][r]);
    out.line.push_back(line[r]);
  }
  return out;
}

std::string DataTable::ColumnList() const {
  std::string s;
  for (const std::string& c : columns) s += (s.empty() ? "" : ", ") + c;
  return s;
}

Result<DataTable> ParseDataTable(const std::string& name, std::string_view text) {
  DataTable t;
  t.name = name;
  size_t pos = 0, line_no = 0;
  auto next_line = [&](std::string_view& line) {
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      line = text.substr(pos, end - pos);
      pos = end + 1;
      ++line_no;
      if (line.find_first_not_of(" \t\r") != std::string_view::npos) return true;
    }
    return false;
  };
  std::string_view line;
  if (!next_line(line)) return Fail(ErrorCode::kInvalidArgument, name + ": empty (a header line and one row per plant are expected)");
  t.columns = SplitCsvLine(line);
  std::set<std::string> seen;
  for (const std::string& c : t.columns) {
    if (c.empty()) return Fail(ErrorCode::kInvalidArgument, name + ":" + std::to_string(line_no) + ": a column has no name");
    if (!seen.insert(c).second)
      return Fail(ErrorCode::kInvalidArgument, name + ":" + std::to_string(line_no) + ": column '" + Printable(c) + "' appears twice");
  }
  const size_t width = t.columns.size();
  t.cells.assign(width, {});
  while (next_line(line)) {
    std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != width)
      return Fail(ErrorCode::kInvalidArgument, name + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                                                   " fields where the header has " + std::to_string(width));
    for (size_t c = 0; c < width; ++c) t.cells[c].push_back(std::move(f[c]));
    t.line.push_back(line_no);
  }
  Retype(t);
  return t;
}


DataTable TableFromRows(const std::string& name, std::vector<std::string> columns, const std::vector<std::vector<std::string>>& rows) {
  DataTable t;
  t.name = name;
  t.columns = std::move(columns);
  t.cells.assign(t.columns.size(), {});
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t c = 0; c < t.columns.size(); ++c) t.cells[c].push_back(c < rows[r].size() ? rows[r][c] : "");
    t.line.push_back(r + 2);  // as if the header were line 1
  }
  Retype(t);
  return t;
}

Result<DataTable> WidenTraits(const DataTable& in) {
  const int trait = in.Find("trait"), value = in.Find("value");
  if (trait < 0 || value < 0) return in;
  DataTable out;
  out.name = in.name;
  // The columns naming a row: all but trait, value, and what belongs to one value (its unit and
  // uncertainty).
  auto of_the_value = [&](size_t c) {
    return static_cast<int>(c) == trait || static_cast<int>(c) == value || in.columns[c] == "unit" || in.columns[c] == "uncertainty" ||
           in.columns[c] == "uncertainty_source";
  };
  std::vector<size_t> keys;
  for (size_t c = 0; c < in.columns.size(); ++c)
    if (!of_the_value(c)) keys.push_back(c), out.columns.push_back(in.columns[c]);
  std::map<std::vector<std::string>, size_t> row_of;
  std::map<std::string, size_t> column_of;
  std::vector<std::vector<std::string>> rows;  // per row, per column
  for (size_t r = 0; r < in.rows(); ++r) {
    std::vector<std::string> key;
    for (size_t c : keys) key.push_back(in.cells[c][r]);
    auto [it, fresh] = row_of.emplace(key, rows.size());
    if (fresh) rows.push_back(key), out.line.push_back(in.line[r]);
    const std::string& name = in.cells[trait][r];
    auto col = column_of.find(name);
    if (col == column_of.end()) {
      if (std::find(out.columns.begin(), out.columns.end(), name) != out.columns.end())
        return Fail(ErrorCode::kInvalidArgument, in.name + ":" + std::to_string(in.line[r]) + ": trait '" + Printable(name) +
                                                     "' has the name of a column");
      col = column_of.emplace(name, out.columns.size()).first;
      out.columns.push_back(name);
    }
    std::vector<std::string>& row = rows[it->second];
    row.resize(out.columns.size());
    if (!row[col->second].empty())
      return Fail(ErrorCode::kInvalidArgument, in.name + ":" + std::to_string(in.line[r]) + ": trait '" + Printable(name) +
                                                   "' a second time for the same scan");
    row[col->second] = in.cells[value][r];
  }
  // A long table of n rows can name n scans and n traits: refuse what would not fit in memory.
  constexpr double kMaxCells = 5e6;
  if (static_cast<double>(rows.size()) * static_cast<double>(out.columns.size()) > kMaxCells)
    return Fail(ErrorCode::kInvalidArgument, in.name + ": " + std::to_string(rows.size()) + " scans by " +
                                                 std::to_string(column_of.size()) + " traits is more than " +
                                                 std::to_string(static_cast<long>(kMaxCells)) + " cells");
  out.cells.assign(out.columns.size(), {});
  for (auto& row : rows) {
    row.resize(out.columns.size());
    for (size_t c = 0; c < out.columns.size(); ++c) out.cells[c].push_back(row[c]);
  }
  Retype(out);
  return out;
}

Result<DataTable> JoinOn(const DataTable& table, const DataTable& other) {
  // The plant's id first, under any of its names (the registry calls it id, exports plant);
  // then the first column both have.
  int key = -1, other_key = -1;
  for (const char* a : {"plant", "plant_id", "id"})
    for (const char* b : {"plant", "plant_id", "id"})
      if (key < 0 && table.Find(a) >= 0 && other.Find(b) >= 0) key = table.Find(a), other_key = other.Find(b);
  for (size_t c = 0; c < table.columns.size() && key < 0; ++c)
    if (const int o = other.Find(table.columns[c]); o >= 0) key = static_cast<int>(c), other_key = o;
  if (key < 0)
    return Fail(ErrorCode::kInvalidArgument, other.name + ": shares no column with " + table.name + " to join on (its columns: " +
                                                 other.ColumnList() + "; " + table.name + "'s: " + table.ColumnList() + ")");
  std::map<std::string, size_t> row_of;
  for (size_t r = 0; r < other.rows(); ++r)
    if (!row_of.emplace(other.cells[other_key][r], r).second)
      return Fail(ErrorCode::kInvalidArgument, other.name + ":" + std::to_string(other.line[r]) + ": " + other.columns[other_key] +
                                                   " '" + Printable(other.cells[other_key][r]) + "' a second time: each must be once to join on");
  DataTable out = table;
  for (size_t c = 0; c < other.columns.size(); ++c) {
    if (static_cast<int>(c) == other_key || out.Find(other.columns[c]) >= 0) continue;  // the table's own value stands
    out.columns.push_back(other.columns[c]);
    std::vector<std::string> cells;
    for (size_t r = 0; r < table.rows(); ++r) {
      const auto it = row_of.find(table.cells[key][r]);
      cells.push_back(it == row_of.end() ? "" : other.cells[c][it->second]);
    }
    out.cells.push_back(std::move(cells));
  }
  Retype(out);
  return out;
}

Result<DataTable> ReadDataTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return ParseDataTable(path, s.str());
}

Result<DataTable> ReadTraitsTable(const std::string& path, const std::vector<std::string>& joins) {
  auto read = ReadDataTable(path);
  if (!read) return read;
  auto table = WidenTraits(*read);
  for (const std::string& join : joins) {
    if (!table) return table;
    auto other = ReadDataTable(join);
    if (!other) return other;
    table = JoinOn(*table, *other);
  }
  return table;
}

Result<size_t> NumericColumn(const DataTable& t, std::string_view column, bool must_vary) {
  const int c = t.Find(column);
  if (c < 0)
    return Fail(ErrorCode::kInvalidArgument, t.name + ": no column '" + Printable(column) + "' (columns: " + t.ColumnList() + ")");
  if (!t.numeric[c]) {
    for (size_t r = 0; r < t.rows(); ++r) {
      double v = 0;
      if (!IsMissing(t.cells[c][r]) && !ParseNumber(t.cells[c][r], v))
        return Fail(ErrorCode::kInvalidArgument, t.name + ":" + std::to_string(t.line[r]) + ": column '" + Printable(column) +
                                                     "' holds '" + Printable(t.cells[c][r]) + "', not a number");
    }
    return Fail(ErrorCode::kInvalidArgument, t.name + ": column '" + Printable(column) + "' has no values");
  }
  if (must_vary) {
    double first = kMissing;
    bool varies = false;
    for (double v : t.values[c]) {
      if (std::isnan(v)) continue;
      if (std::isnan(first)) first = v;
      else if (v != first) varies = true;
    }
    if (!varies)
      return Fail(ErrorCode::kInvalidArgument,
                  t.name + ": column '" + Printable(column) + "' is constant (" + std::to_string(first) + "): nothing to explain");
  }
  return static_cast<size_t>(c);
}

}  // namespace phenorig::analysis
