#pragma once
/// @file A flat set of named parameters, as read from a params file, for building planners by name
/// without the planning layer knowing any file format.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dep {

/// Parameters as dotted keys ("dep.d_min_m") with text values and where each came from
/// ("params.yaml:12"), so errors can name the file and line. Typed getters throw ConfigError naming
/// the source and key; `requireAllUsed()` rejects keys no getter asked for (typos).
class ParamSet {
 public:
  /// Sets `key` to `value`; `source` names where it came from (for error messages).
  void set(const std::string& key, const std::string& value, const std::string& source = "");
  [[nodiscard]] bool has(const std::string& key) const;
  /// The text of `key` without marking it used (for reports and serialisation); nothing if absent.
  [[nodiscard]] std::optional<std::string> peek(const std::string& key) const;
  /// Where `key` came from, as given to set() ("" if absent or none was given).
  [[nodiscard]] std::string source(const std::string& key) const;
  /// The keys under `prefix` + "." with the prefix removed (e.g. sub("dep")); error messages
  /// still name the full key ("dep.d_min_m").
  [[nodiscard]] ParamSet sub(const std::string& prefix) const;

  /// Replaces `*value` by the parameter if present (and marks it used). Throws ConfigError if the
  /// text is not a finite number / integer / boolean (true/false/1/0) / list of numbers.
  void get(const std::string& key, double* value) const;
  void get(const std::string& key, int* value) const;
  void get(const std::string& key, bool* value) const;
  void get(const std::string& key, std::string* value) const;
  void get(const std::string& key, std::vector<double>* value) const;

  /// Throws ConfigError listing every key never read by a getter.
  void requireAllUsed(const std::string& what) const;
  [[nodiscard]] std::vector<std::string> keys() const;
  [[nodiscard]] bool empty() const { return values_.empty(); }

 private:
  struct Entry {
    std::string value;
    std::string source;
  };
  [[nodiscard]] const Entry* find(const std::string& key) const;
  [[nodiscard]] std::string where(const std::string& key) const;
  std::map<std::string, Entry> values_;
  std::string prefix_;  // removed by sub(), put back in messages
  mutable std::set<std::string> used_;
};

}  // namespace dep
