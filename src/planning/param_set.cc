#include "dep/planning/param_set.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "dep/core/config_error.h"

namespace dep {

void ParamSet::set(const std::string& key, const std::string& value, const std::string& source) {
  values_[key] = {value, source};
}

bool ParamSet::has(const std::string& key) const { return values_.count(key) != 0; }

std::optional<std::string> ParamSet::peek(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second.value;
}

std::string ParamSet::source(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? std::string() : it->second.source;
}

ParamSet ParamSet::sub(const std::string& prefix) const {
  ParamSet out;
  const std::string p = prefix + ".";
  out.prefix_ = prefix_ + p;
  for (const auto& [k, e] : values_) {
    if (k.compare(0, p.size(), p) == 0) out.values_[k.substr(p.size())] = e;
  }
  return out;
}

const ParamSet::Entry* ParamSet::find(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return nullptr;
  used_.insert(key);
  return &it->second;
}

std::string ParamSet::where(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end() || it->second.source.empty()) return prefix_ + key;
  return it->second.source + ": " + prefix_ + key;
}

namespace {
bool parseDouble(const std::string& s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str()) return false;
  while (*end == ' ') ++end;
  if (*end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}
}  // namespace

void ParamSet::get(const std::string& key, double* value) const {
  const Entry* e = find(key);
  if (e == nullptr) return;
  if (!parseDouble(e->value, value)) {
    throw ConfigError(where(key), "expected a finite number, got \"" + e->value + "\"");
  }
}

void ParamSet::get(const std::string& key, int* value) const {
  const Entry* e = find(key);
  if (e == nullptr) return;
  double v = 0.0;
  if (!parseDouble(e->value, &v) || v != std::floor(v) || std::abs(v) > 2e9) {
    throw ConfigError(where(key), "expected an integer, got \"" + e->value + "\"");
  }
  *value = static_cast<int>(v);
}

void ParamSet::get(const std::string& key, bool* value) const {
  const Entry* e = find(key);
  if (e == nullptr) return;
  if (e->value == "true" || e->value == "1") {
    *value = true;
  } else if (e->value == "false" || e->value == "0") {
    *value = false;
  } else {
    throw ConfigError(where(key), "expected true or false, got \"" + e->value + "\"");
  }
}

void ParamSet::get(const std::string& key, std::string* value) const {
  const Entry* e = find(key);
  if (e != nullptr) *value = e->value;
}

void ParamSet::get(const std::string& key, std::vector<double>* value) const {
  const Entry* e = find(key);
  if (e == nullptr) return;
  // Lists are stored as comma-separated numbers, optionally in brackets.
  std::string s = e->value;
  if (!s.empty() && s.front() == '[') s.erase(0, 1);
  if (!s.empty() && s.back() == ']') s.pop_back();
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto first = item.find_first_not_of(' ');
    double v = 0.0;
    if (first == std::string::npos || !parseDouble(item.substr(first), &v)) {
      throw ConfigError(where(key), "expected a list of finite numbers, got \"" + e->value + "\"");
    }
    out.push_back(v);
  }
  *value = out;
}

void ParamSet::requireAllUsed(const std::string& what) const {
  std::string unknown;
  for (const auto& [k, e] : values_) {
    if (used_.count(k) != 0) continue;
    unknown += (unknown.empty() ? "" : ", ") + where(k);
  }
  if (!unknown.empty()) throw ConfigError(what, "unknown parameter(s): " + unknown);
}

std::vector<std::string> ParamSet::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, e] : values_) out.push_back(k);
  return out;
}

}  // namespace dep
