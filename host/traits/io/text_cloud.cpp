#include "text_cloud.hpp"

#include <charconv>
#include <fstream>

namespace phenorig::traits {

namespace {

// Splits on commas, semicolons and whitespace; runs of separators count as one.
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',' || ch == ';' || ch == ' ' || ch == '\t' || ch == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool ParseNumber(const std::string& s, double& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size();
}

std::vector<std::string> DefaultColumns(size_t n) {
  if (n == 3) return {"x", "y", "z"};
  if (n == 6) return {"x", "y", "z", "r", "g", "b"};
  if (n == 9) return {"x", "y", "z", "r", "g", "b", "nx", "ny", "nz"};
  return {};
}

}  // namespace

Result<Cloud> ReadTextCloud(const std::string& path, const std::string& spec) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot open for reading");
  std::vector<std::string> columns;
  if (!spec.empty()) columns = Split(spec);
  Cloud cloud;
  std::string line;
  int line_no = 0;
  bool first = true;
  auto index_of = [&](const char* name) {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  };
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, inx = -1, iny = -1, inz = -1;
  auto resolve = [&]() -> Result<void> {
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
    return {};
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> values = Split(line);
    if (values.empty() || line[0] == '#') continue;
    if (first) {
      first = false;
      double probe;
      if (columns.empty() && !ParseNumber(values[0], probe)) {
        columns = values;  // a header line of names
        if (auto ok = resolve(); !ok) return tl::unexpected(ok.error());
        continue;
      }
      if (columns.empty()) columns = DefaultColumns(values.size());
      if (columns.empty())
        return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": " +
                                                     std::to_string(values.size()) +
                                                     " columns and no header: give a column spec (e.g. x,y,z,_,intensity)");
      if (auto ok = resolve(); !ok) return tl::unexpected(ok.error());
    }
    if (values.size() != columns.size())
      return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": expected " +
                                                   std::to_string(columns.size()) + " values, found " +
                                                   std::to_string(values.size()));
    std::vector<double> v(values.size());
    for (size_t i = 0; i < values.size(); ++i)
      if (columns[i] != "_" && !ParseNumber(values[i], v[i]))
        return Fail(ErrorCode::kInvalidArgument, path + ":" + std::to_string(line_no) + ": '" + values[i] +
                                                     "' in column " + std::to_string(i + 1) + " (" + columns[i] +
                                                     ") is not a number");
    cloud.xyz.emplace_back(static_cast<float>(v[ix]), static_cast<float>(v[iy]), static_cast<float>(v[iz]));
    if (ir >= 0 && ig >= 0 && ib >= 0)
      cloud.rgb.push_back({static_cast<uint8_t>(v[ir]), static_cast<uint8_t>(v[ig]), static_cast<uint8_t>(v[ib])});
    if (inx >= 0 && iny >= 0 && inz >= 0)
      cloud.normals.emplace_back(static_cast<float>(v[inx]), static_cast<float>(v[iny]), static_cast<float>(v[inz]));
    for (size_t i = 0; i < columns.size(); ++i)
      if (auto it = cloud.scalars.find(columns[i]); it != cloud.scalars.end()) it->second.push_back(static_cast<float>(v[i]));
  }
  return cloud;
}

}  // namespace phenorig::traits
