#pragma once
/// @file The exception for bad user input (files, fields, flags, parameters).

#include <stdexcept>
#include <string>

namespace dep {

/// Thrown when user-supplied configuration is invalid. The message names where the problem is
/// (file, line, field) and what was expected; `what()` is ready to show to a user.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
  /// "<where>: <message>", e.g. ConfigError("scenario.yaml:12 bounds.min", "expected 3 numbers").
  ConfigError(const std::string& where, const std::string& message)
      : std::runtime_error(where.empty() ? message : where + ": " + message) {}
};

/// Throws ConfigError(`field`, ...) unless `value` is finite.
void requireFinite(double value, const std::string& field);
/// Throws ConfigError unless `value` is finite and > 0.
void requirePositive(double value, const std::string& field);
/// Throws ConfigError unless `value` is finite and >= 0.
void requireNonNegative(double value, const std::string& field);
/// Throws ConfigError unless `value` is finite and in [lo, hi].
void requireInRange(double value, double lo, double hi, const std::string& field);

}  // namespace dep
