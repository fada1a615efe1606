// The only file that includes toml++ (it is heavy to compile).
#include "toml_reader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "printable.hpp"
#include "toml_guard.hpp"

namespace phenorig {

namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}


}  // namespace

ConfigError::ConfigError(const std::string& message) : std::runtime_error(OneLine(message)) {}

TomlReader::TomlReader(const toml::table& table, std::string file, std::string section)
    : table_(table), file_(std::move(file)), section_(std::move(section)) {}

std::string TomlReader::Where(const toml::node* node) const {
  std::string w = file_;
  if (node != nullptr && node->source().begin.line > 0)
    w += ":" + std::to_string(node->source().begin.line) + ":" + std::to_string(node->source().begin.column);
  return w;
}

void TomlReader::Fail(const std::string& key, const std::string& message) const {
  const toml::node* node = table_.get(key);
  const std::string name = section_.empty() ? key : section_ + "." + key;
  throw ConfigError(Where(node) + ": " + name + ": " + message);
}

bool TomlReader::Has(const char* key) const { return table_.get(key) != nullptr; }

const toml::node* TomlReader::Get(const char* key) {
  used_.insert(key);
  return table_.get(key);
}

void TomlReader::Read(const char* key, std::string& out) {
  if (const toml::node* n = Get(key)) {
    if (!n->is_string()) Fail(key, "expected a string in quotes");
    out = n->as_string()->get();
  }
}

void TomlReader::Read(const char* key, double& out) {
  if (const toml::node* n = Get(key)) {
    if (n->is_floating_point()) out = n->as_floating_point()->get();
    else if (n->is_integer()) out = static_cast<double>(n->as_integer()->get());
    else Fail(key, "expected a number");
  }
}

void TomlReader::Read(const char* key, int& out) {
  if (const toml::node* n = Get(key)) {
    if (!n->is_integer()) Fail(key, "expected a whole number");
    const int64_t v = n->as_integer()->get();
    if (v < INT32_MIN || v > INT32_MAX) Fail(key, "number out of range");
    out = static_cast<int>(v);
  }
}

void TomlReader::Read(const char* key, bool& out) {
  if (const toml::node* n = Get(key)) {
    if (!n->is_boolean()) Fail(key, "expected true or false");
    out = n->as_boolean()->get();
  }
}

void TomlReader::Read(const char* key, std::vector<double>& out) {
  if (const toml::node* n = Get(key)) {
    if (!n->is_array()) Fail(key, "expected an array of numbers, e.g. [0, 90, 180]");
    out.clear();
    for (const toml::node& e : *n->as_array()) {
      if (e.is_floating_point()) out.push_back(e.as_floating_point()->get());
      else if (e.is_integer()) out.push_back(static_cast<double>(e.as_integer()->get()));
      else Fail(key, "expected an array of numbers");
    }
  }
}

std::optional<TomlReader> TomlReader::Table(const char* key) {
  const toml::node* n = Get(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_table()) Fail(key, "expected a table [" + (section_.empty() ? "" : section_ + ".") + key + "]");
  return TomlReader(*n->as_table(), file_, section_.empty() ? key : section_ + "." + key);
}

std::vector<std::string> TomlReader::Keys() const {
  std::vector<std::string> keys;
  for (const auto& [k, v] : table_) keys.emplace_back(k.str());
  return keys;
}

std::string TomlReader::ReadScalarAsString(const std::string& key) {
  used_.insert(key);
  const toml::node* n = table_.get(key);
  if (n == nullptr) Fail(key, "missing");
  if (n->is_string()) return n->as_string()->get();
  if (n->is_integer()) return std::to_string(n->as_integer()->get());
  Fail(key, "expected a number or a string");
}

void TomlReader::Finish() const {
  std::vector<std::string> known(used_.begin(), used_.end());
  for (const auto& [k, v] : table_) {
    const std::string key(k.str());
    if (used_.count(key)) continue;
    std::string hint;
    size_t best = 3;  // suggest only close matches: two edits, or a key missing its unit suffix
    for (const std::string& candidate : known) {
      const bool prefix = candidate.rfind(key + "_", 0) == 0;
      const size_t d = prefix ? 1 : EditDistance(key, candidate);
      if (d < best) best = d, hint = " (did you mean '" + candidate + "'?)";
    }
    const std::string name = section_.empty() ? key : section_ + "." + key;
    std::string where = file_;
    if (k.source().begin.line > 0)
      where += ":" + std::to_string(k.source().begin.line) + ":" + std::to_string(k.source().begin.column);
    throw ConfigError(where + ": unknown key '" + name + "'" + hint);
  }
}

TomlDocument::TomlDocument(const std::string& path) : path_(path), table_(nullptr) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError(path + ": no such file");
  if (!std::filesystem::is_regular_file(status)) throw ConfigError(path + ": not a file (a TOML file is needed)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ConfigError(path + ": " + ec.message());
  if (size > config::kMaxTomlBytes) throw TooLarge(path, size);
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw ConfigError(path + ": cannot read it");
  Parse(text.str());
}

TomlDocument::TomlDocument(const std::string& name, std::string_view text) : path_(name), table_(nullptr) {
  if (text.size() > config::kMaxTomlBytes) throw TooLarge(name, text.size());
  Parse(text);
}

ConfigError TomlDocument::TooLarge(const std::string& name, size_t size) {
  return ConfigError(name + ": " + std::to_string(size) + " bytes is too large for a configuration file (at most " +
                     std::to_string(config::kMaxTomlBytes) + ")");
}

void TomlDocument::Parse(std::string_view content) {
  if (const std::string where = config::TooDeep(content); !where.empty())
    throw ConfigError(path_ + ":" + where + ": nested more than " + std::to_string(config::kMaxTomlDepth) +
                      " levels deep (brackets or a dotted key): not a configuration file");
  try {
    table_ = new toml::table(toml::parse(content, path_));
  } catch (const toml::parse_error& e) {
    std::string where = path_;
    if (e.source().begin.line > 0)
      where += ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column);
    throw ConfigError(where + ": " + Printable(e.description(), 200));
  }
}

bool TomlDocument::Empty() const { return table_->empty(); }

std::string TomlDocument::JsonText() const {
  std::ostringstream out;
  out << toml::json_formatter{*table_};
  return out.str();
}

TomlDocument::~TomlDocument() { delete table_; }

TomlReader TomlDocument::Root() const { return TomlReader(*table_, path_, ""); }

}  // namespace phenorig
