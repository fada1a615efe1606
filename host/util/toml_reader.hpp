// Strict reading of a TOML table into plain option structs: each key read is ticked off, and
// Finish() rejects whatever was not read, so a typo in a rig file is an error with its line and
// column (and the nearest known key), never a silently ignored setting.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "choice.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace phenorig {

// Thrown while loading configuration only: the host returns Result<T> everywhere else.
// Its message is one line: control characters a file quoted into it are shown as \xNN.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message);
};

class TomlReader {
 public:
  // `where` names the table in messages, e.g. "rigs/sim.toml [turntable]".
  TomlReader(const toml::table& table, std::string file, std::string section);

  void Read(const char* key, std::string& out);
  void Read(const char* key, double& out);
  void Read(const char* key, int& out);
  void Read(const char* key, bool& out);
  void Read(const char* key, std::vector<double>& out);
  // One of a fixed set of names, stored as its enum value; any other name is an error at its
  // line that lists the choices. `names[i]` is the name of enum value i.
  template <class Enum, size_t N>
  void ReadChoice(const char* key, Enum& out, const std::array<const char*, N>& names) {
    std::string text;
    Read(key, text);
    if (text.empty() && !Has(key)) return;
    if (const auto value = ChoiceOf<Enum>(names, text)) return (void)(out = *value);
    Fail(key, "must be " + ChoiceList(names) + ", not \"" + text + "\"");
  }
  bool Has(const char* key) const;
  // A sub-table, or nullopt when absent.
  std::optional<TomlReader> Table(const char* key);
  // Every key of this table (for free-form tables such as a register profile).
  std::vector<std::string> Keys() const;
  std::string ReadScalarAsString(const std::string& key);

  // Throws for the first key that nothing read.
  void Finish() const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* Get(const char* key);
  std::string Where(const toml::node* node) const;

  const toml::table& table_;
  std::string file_;
  std::string section_;
  std::set<std::string> used_;
};

// Parses a whole file; a syntax error becomes a ConfigError naming file, line and column. A
// file over 1 MiB, or nested more than 32 levels deep, is refused before it is parsed.
class TomlDocument {
 public:
  explicit TomlDocument(const std::string& path);
  // The same for text already in memory; messages name it `name`.
  TomlDocument(const std::string& name, std::string_view text);
  ~TomlDocument();
  TomlDocument(const TomlDocument&) = delete;
  TomlDocument& operator=(const TomlDocument&) = delete;
  TomlReader Root() const;
  bool Empty() const;  // no keys at all (an empty or comment-only file)
  std::string JsonText() const;  // the whole document as JSON (for options passed on to an API)

 private:
  static ConfigError TooLarge(const std::string& name, size_t size);
  void Parse(std::string_view text);
  std::string path_;
  toml::table* table_;
};

}  // namespace phenorig
