#include "dep/core/config_error.h"

#include <cmath>
#include <sstream>

namespace dep {
namespace {
std::string show(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace

void requireFinite(double value, const std::string& field) {
  if (!std::isfinite(value))
    throw ConfigError(field, "expected a finite number, got " + show(value));
}

void requirePositive(double value, const std::string& field) {
  requireFinite(value, field);
  if (!(value > 0.0)) throw ConfigError(field, "expected a number > 0, got " + show(value));
}

void requireNonNegative(double value, const std::string& field) {
  requireFinite(value, field);
  if (value < 0.0) throw ConfigError(field, "expected a number >= 0, got " + show(value));
}

void requireInRange(double value, double lo, double hi, const std::string& field) {
  requireFinite(value, field);
  if (value < lo || value > hi) {
    throw ConfigError(
        field, "expected a number in [" + show(lo) + ", " + show(hi) + "], got " + show(value));
  }
}

}  // namespace dep
