#include "dep/io/params_file.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "dep/core/config_error.h"

namespace dep {
namespace {
namespace fs = std::filesystem;

constexpr const char* kCommandLineSource = "command line";

bool validSegment(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// Dotted keys: non-empty segments of [A-Za-z0-9_-] joined by '.'.
bool validKey(std::string_view key) {
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string_view seg =
        key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    if (!validSegment(seg)) return false;
    if (dot == std::string_view::npos) return true;
    start = dot + 1;
  }
}

// The proper prefixes of a dotted key at its dots, shortest first ("a.b.c" -> "a", "a.b").
std::vector<std::string> dottedPrefixes(const std::string& key) {
  std::vector<std::string> out;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1))
    out.push_back(key.substr(0, dot));
  return out;
}

std::string trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::string quote(std::string_view s) {
  std::string out(1, '"');
  out.append(s);
  out.push_back('"');
  return out;
}

int lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

/// Walks one YAML document, adding its leaves to a ParamSet; every error names file and line.
class Flattener {
 public:
  explicit Flattener(std::string file) : file_(std::move(file)) {}

  void readRoot(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull()) return;  // only comments: no parameters
    if (!root.IsMap())
      throw ConfigError(at(root), "expected a map of parameters at the top level (key: value)");
    readMap(root, "");
    rejectValueGroupClashes();
  }

  ParamSet take() { return std::move(out_); }

 private:
  std::string at(int line) const { return line > 0 ? file_ + ":" + std::to_string(line) : file_; }
  std::string at(const YAML::Node& n) const { return at(lineOf(n)); }

  void readMap(const YAML::Node& map, const std::string& prefix) {
    for (const auto& kv : map) {
      const YAML::Node& k = kv.first;
      const YAML::Node& v = kv.second;
      if (!k.IsScalar())
        throw ConfigError(at(k), "expected a plain key (letters, digits, '_', '-', '.')");
      const std::string& name = k.Scalar();
      if (!validKey(name))
        throw ConfigError(at(k), "bad key " + quote(name) +
                                     ": expected letters, digits, '_' or '-', parts joined by '.'");
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      const int line = lineOf(k);
      if (v.IsNull() || !v.IsDefined())
        throw ConfigError(at(line), key + ": no value (null); give a value or remove the key");
      if (v.IsMap()) {
        readMap(v, key);
      } else if (v.IsSequence()) {
        add(key, listText(v, key), line);
      } else {
        add(key, v.Scalar(), line);
      }
    }
  }

  std::string listText(const YAML::Node& seq, const std::string& key) const {
    std::string text = "[";
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      const std::string where = key + "[" + std::to_string(i) + "]";
      if (item.IsNull())
        throw ConfigError(at(item.IsDefined() ? lineOf(item) : lineOf(seq)),
                          where + ": no value (null) in a list");
      if (!item.IsScalar())
        throw ConfigError(at(item), where + ": lists may hold only numbers or words, got a " +
                                        (item.IsMap() ? "map" : "list"));
      if (item.Scalar().find(',') != std::string::npos)
        throw ConfigError(at(item), where + ": a list item must not contain ','");
      text += (i ? ", " : "") + item.Scalar();
    }
    return text + "]";
  }

  void add(const std::string& key, const std::string& value, int line) {
    const auto [it, inserted] = lines_.emplace(key, line);
    if (!inserted)
      throw ConfigError(at(line), "duplicate key " + key + " (first given at line " +
                                      std::to_string(it->second) + ")");
    out_.set(key, value, at(line));
  }

  // A key that is both a value and a group has no meaning (and no nested JSON form).
  void rejectValueGroupClashes() const {
    for (const auto& [key, line] : lines_) {
      for (const std::string& p : dottedPrefixes(key)) {
        const auto it = lines_.find(p);
        if (it == lines_.end()) continue;
        throw ConfigError(at(line), key + ": " + p + " is already a value (line " +
                                        std::to_string(it->second) + "), so it cannot be a group");
      }
    }
  }

  std::string file_;
  ParamSet out_;
  std::map<std::string, int> lines_;
};

// Decimal number text: [+-] digits [. digits] [e [+-] digits], at least one mantissa digit.
bool isDecimalNumber(std::string_view s, bool* integral) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  const std::size_t int_start = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  // Leading zeros ("007") mark an identifier, not a number; keep such text a string.
  if (digits > 1 && s[int_start] == '0') return false;
  *integral = true;
  if (i < s.size() && s[i] == '.') {
    *integral = false;
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    *integral = false;
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

// A number, or nothing for text that is not a finite decimal number.
std::optional<nlohmann::json> numberJson(const std::string& s) {
  bool integral = false;
  if (!isDecimalNumber(s, &integral)) return std::nullopt;
  if (integral) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (errno == 0 && *end == '\0') return nlohmann::json(static_cast<std::int64_t>(v));
  }
  const double d = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(d)) return std::nullopt;
  return nlohmann::json(d);
}

// JSON value of one scalar text.
nlohmann::json scalarJson(const std::string& text) {
  const std::string s = trim(text);
  if (s == "true") return true;
  if (s == "false") return false;
  if (auto n = numberJson(s)) return *n;
  return text;
}

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(trim(std::string_view(s).substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

nlohmann::json valueJson(const std::string& text) {
  const std::string s = trim(text);
  if (s.size() >= 2 && s.front() == '[' && s.back() == ']') {
    nlohmann::json arr = nlohmann::json::array();
    const std::string inner = trim(std::string_view(s).substr(1, s.size() - 2));
    if (inner.empty()) return arr;
    for (const std::string& item : splitCommas(inner)) arr.push_back(scalarJson(item));
    return arr;
  }
  if (s.find(',') != std::string::npos) {
    nlohmann::json arr = nlohmann::json::array();
    for (const std::string& item : splitCommas(s)) {
      auto n = numberJson(item);
      if (!n) return text;
      arr.push_back(*n);
    }
    return arr;
  }
  return scalarJson(text);
}

std::vector<std::string> splitDots(const std::string& key) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    out.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return out;
    start = dot + 1;
  }
}

}  // namespace

ParamSet loadParamsFile(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError(name, "params file not found");
  if (fs::is_directory(file, ec)) throw ConfigError(name, "is a folder, expected a params file");
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in || in.bad()) throw ConfigError(name, "cannot read the params file");

  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text.str());
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
    throw ConfigError(name + line, "invalid YAML: " + e.msg);
  }
  if (docs.size() > 1)
    throw ConfigError(name + ":" + std::to_string(lineOf(docs[1])),
                      "expected one YAML document, found a second one");
  Flattener f(name);
  if (!docs.empty()) f.readRoot(docs.front());
  return f.take();
}

void applyParamOverride(ParamSet& params, const std::string& key_equals_value) {
  const std::string where = "--set " + quote(key_equals_value);
  const std::size_t eq = key_equals_value.find('=');
  if (eq == std::string::npos)
    throw ConfigError(where, "expected key=value, e.g. dep.gain.range_m=3");
  const std::string key = trim(std::string_view(key_equals_value).substr(0, eq));
  const std::string value = trim(std::string_view(key_equals_value).substr(eq + 1));
  if (!validKey(key))
    throw ConfigError(where, "bad key " + quote(key) +
                                 ": expected letters, digits, '_' or '-', parts joined by '.'");
  if (value.empty()) throw ConfigError(where, "no value after '='");
  for (const std::string& p : dottedPrefixes(key)) {
    if (params.has(p))
      throw ConfigError(where, p + " is a value (" + params.source(p) + "), so " + key +
                                   " cannot be set under it");
  }
  const std::string group = key + ".";
  for (const std::string& k : params.keys()) {
    if (k.compare(0, group.size(), group) == 0)
      throw ConfigError(where, key + " is a group (it holds " + k + "), not a value");
  }
  params.set(key, value, kCommandLineSource);
}

std::string paramSetToJson(const ParamSet& params) {
  nlohmann::json root = nlohmann::json::object();  // std::map-backed: keys sorted at each level
  for (const std::string& key : params.keys()) {
    std::vector<std::string> path = splitDots(key);
    // Below a prefix that is itself a value, the rest of the key stays one flat name.
    for (std::size_t n = 1; n < path.size(); ++n) {
      std::string prefix = path[0];
      for (std::size_t i = 1; i < n; ++i) prefix += "." + path[i];
      if (!params.has(prefix)) continue;
      std::string flat = path[n - 1];
      for (std::size_t i = n; i < path.size(); ++i) flat += "." + path[i];
      path.resize(n - 1);
      path.push_back(flat);
      break;
    }
    nlohmann::json* node = &root;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) node = &(*node)[path[i]];
    (*node)[path.back()] = valueJson(params.peek(key).value_or(""));
  }
  return root.dump(2);
}

}  // namespace dep
