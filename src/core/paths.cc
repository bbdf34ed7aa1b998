#include "dep/core/paths.h"

#include <cstdlib>

#include "dep/core/config_error.h"

namespace dep {

std::filesystem::path worldsDir(const std::filesystem::path& fallback) {
  // Reading the environment is configuration, not mutable state: it is read once per call.
  const char* env = std::getenv("DEP_WORLDS_DIR");
  if (env != nullptr && env[0] != '\0') return std::filesystem::path(env);
  return fallback;
}

std::string expandVariables(const std::string& text,
                            const std::function<bool(const std::string&, std::string*)>& lookup,
                            const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") == 0) {
      const std::size_t end = text.find('}', i + 2);
      if (end == std::string::npos)
        throw ConfigError(where, "unterminated '${' in \"" + text + "\"");
      const std::string name = text.substr(i + 2, end - i - 2);
      std::string value;
      if (!lookup(name, &value)) {
        throw ConfigError(where, "unknown variable ${" + name + "} in \"" + text + "\"");
      }
      out += value;
      i = end + 1;
    } else {
      out += text[i++];
    }
  }
  return out;
}

}  // namespace dep
