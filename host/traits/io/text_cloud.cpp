#include "text_cloud.hpp"

#include <charconv>
#include <string_view>

#include "util/printable.hpp"

namespace phenorig::traits {

namespace {

bool IsSeparator(char ch) { return ch == ',' || ch == ';' || ch == ' ' || ch == '\t' || ch == '\r'; }

// Splits on commas, semicolons and whitespace; runs of separators count as one.
std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSeparator(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsSeparator(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool ParseNumber(std::string_view s, double& v) {
  const char* first = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto [p, ec] = std::from_chars(first, s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

// Digits after the decimal point (before any exponent), or -1 for a number without one.
int Decimals(std::string_view s) {
  const size_t dot = s.find('.');
  if (dot == std::string_view::npos) return -1;
  size_t end = s.find_first_of("eE", dot);
  if (end == std::string_view::npos) end = s.size();
  return static_cast<int>(end - dot - 1);
}

std::vector<std::string> DefaultColumns(size_t n) {
  if (n == 3) return {"x", "y", "z"};
  if (n == 6) return {"x", "y", "z", "r", "g", "b"};
  if (n == 9) return {"x", "y", "z", "r", "g", "b", "nx", "ny", "nz"};
  return {};
}

bool IsName(std::string_view s) {
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == '/'))
      return false;
  return !s.empty();
}

}  // namespace

Result<Cloud> ParseTextCloud(const std::string& path, std::string_view text, const std::string& spec) {
  std::vector<std::string> columns;
  if (!spec.empty())
    for (std::string_view c : Split(spec)) columns.emplace_back(c);
  Cloud cloud;
  int line_no = 0;
  auto bad = [&](const std::string& what) {
    return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " + what);
  };
  auto index_of = [&](const char* name) {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  };
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, inx = -1, iny = -1, inz = -1;
  std::vector<std::vector<float>*> scalar_of;  // per column, or null
  auto resolve = [&]() -> Result<void> {
    for (size_t i = 0; i < columns.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (columns[i] == columns[k] && columns[i] != "_")
          return Fail(ErrorCode::kInvalidArgument, path + ": column '" + Printable(columns[i]) + "' appears twice (columns " +
                                                       std::to_string(k + 1) + " and " + std::to_string(i + 1) + ")");
    ix = index_of("x"), iy = index_of("y"), iz = index_of("z");
    if (ix < 0 || iy < 0 || iz < 0)
      return Fail(ErrorCode::kInvalidArgument, path + ": the columns (" + std::to_string(columns.size()) +
                                                   ") need x, y and z; give a column spec such as x,y,z,_,intensity");
    ir = index_of("r"), ig = index_of("g"), ib = index_of("b");
    inx = index_of("nx"), iny = index_of("ny"), inz = index_of("nz");
    for (const std::string& c : columns)
      if (c != "_" && c != "x" && c != "y" && c != "z" && c != "r" && c != "g" && c != "b" && c != "nx" &&
          c != "ny" && c != "nz")
        cloud.scalars[c];
    for (const std::string& c : columns) {
      auto it = cloud.scalars.find(c);
      scalar_of.push_back(it == cloud.scalars.end() ? nullptr : &it->second);
    }
    return {};
  };
  // Writers that print a fixed number of decimals (most do) show a file cut off mid-number: its
  // last line, without a line end, has fewer decimals in some column than every line before.
  std::vector<int> decimals;  // per column: the decimals every line had so far, -2 where they varied
  bool origin_set = false;
  bool first = true;
  size_t pos = 0;
  std::vector<double> v;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    const bool terminated = eol != std::string_view::npos;
    if (!terminated) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    for (char ch : line)
      if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\r')
        return bad("a control byte (" + Printable(std::string_view(&ch, 1)) + "): not a text cloud");
    const std::vector<std::string_view> values = Split(line);
    if (values.empty() || line[line.find_first_not_of(" \t")] == '#') continue;
    if (first) {
      first = false;
      double probe;
      if (columns.empty() && !ParseNumber(values[0], probe)) {
        for (std::string_view name : values) {
          if (!IsName(name)) return bad("'" + Printable(name) + "' is neither a number nor a column name");
          columns.emplace_back(name);
        }
        if (auto ok = resolve(); !ok) return tl::unexpected(ok.error());
        continue;
      }
      if (columns.empty()) columns = DefaultColumns(values.size());
      if (columns.empty())
        return bad(std::to_string(values.size()) + " columns and no header: give a column spec (e.g. x,y,z,_,intensity)");
      if (auto ok = resolve(); !ok) return tl::unexpected(ok.error());
      decimals.assign(columns.size(), -3);
    }
    if (decimals.empty()) decimals.assign(columns.size(), -3);
    if (values.size() != columns.size())
      return bad("expected " + std::to_string(columns.size()) + " values, found " + std::to_string(values.size()) +
                 (terminated ? "" : " (the file ends mid-line: truncated?)"));
    v.resize(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
      if (columns[i] == "_") continue;
      if (!ParseNumber(values[i], v[i]))
        return bad("'" + Printable(values[i]) + "' in column " + std::to_string(i + 1) + " (" + Printable(columns[i]) +
                   ") is not a number");
      const int d = Decimals(values[i]);
      if (!terminated && decimals[i] >= 0 && d < decimals[i])
        return bad("the file ends mid-number: '" + Printable(values[i]) + "' in column " + std::to_string(i + 1) + " has " +
                   std::to_string(std::max(d, 0)) + " decimals where every line before has " + std::to_string(decimals[i]) +
                   " (truncated file?)");
      decimals[i] = decimals[i] == -3 ? d : (decimals[i] == d ? d : -2);
    }
    const Eigen::Vector3d p(v[ix], v[iy], v[iz]);
    // Field coordinates keep their precision through an origin near the first point.
    if (!origin_set && p.allFinite()) cloud.origin = OriginFor(p, p), origin_set = true;
    cloud.xyz.push_back((p - cloud.origin).cast<float>());
    if (ir >= 0 && ig >= 0 && ib >= 0)
      cloud.rgb.push_back({static_cast<uint8_t>(std::clamp(v[ir], 0.0, 255.0)), static_cast<uint8_t>(std::clamp(v[ig], 0.0, 255.0)),
                           static_cast<uint8_t>(std::clamp(v[ib], 0.0, 255.0))});
    if (inx >= 0 && iny >= 0 && inz >= 0)
      cloud.normals.emplace_back(static_cast<float>(v[inx]), static_cast<float>(v[iny]), static_cast<float>(v[inz]));
    for (size_t i = 0; i < columns.size(); ++i)
      if (scalar_of[i] != nullptr) scalar_of[i]->push_back(static_cast<float>(v[i]));
  }
  return cloud;
}

}  // namespace phenorig::traits
