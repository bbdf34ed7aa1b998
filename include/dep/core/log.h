#pragma once
/// @file A log sink: the library never prints; it reports through one of these.

#include <functional>
#include <string>
#include <string_view>

namespace dep {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

/// Receives messages from library code. The default-constructed sink drops everything.
class LogSink {
 public:
  using Callback = std::function<void(LogLevel, std::string_view)>;
  LogSink() = default;
  explicit LogSink(Callback cb) : cb_(std::move(cb)) {}
  void log(LogLevel level, std::string_view message) const {
    if (cb_) cb_(level, message);
  }
  void debug(std::string_view m) const { log(LogLevel::kDebug, m); }
  void info(std::string_view m) const { log(LogLevel::kInfo, m); }
  void warn(std::string_view m) const { log(LogLevel::kWarning, m); }
  void error(std::string_view m) const { log(LogLevel::kError, m); }

 private:
  Callback cb_;
};

/// "debug", "info", "warning", "error".
[[nodiscard]] std::string_view toString(LogLevel level);

}  // namespace dep
