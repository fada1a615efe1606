#include "data_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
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

int DataTable::Find(std::string_view column) const {
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == column) return static_cast<int>(c);
  return -1;
}

bool DataTable::IsIdentifier(size_t c) const {
  const std::string& n = columns[c];
  return !numeric[c] || n == "id" || (n.size() > 3 && n.compare(n.size() - 3, 3, "_id") == 0);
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
  t.numeric.assign(width, true);
  t.values.assign(width, std::vector<double>(t.rows(), kMissing));
  for (size_t c = 0; c < width; ++c) {
    bool any = false;
    for (size_t r = 0; r < t.rows(); ++r) {
      if (IsMissing(t.cells[c][r])) continue;
      double v = 0;
      if (!ParseNumber(t.cells[c][r], v)) {
        t.numeric[c] = false;
        break;
      }
      t.values[c][r] = v;
      any = true;
    }
    if (!any) t.numeric[c] = false;  // an empty column is nothing to fit
    if (!t.numeric[c]) std::fill(t.values[c].begin(), t.values[c].end(), kMissing);
  }
  return t;
}

Result<DataTable> ReadDataTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return ParseDataTable(path, s.str());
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
