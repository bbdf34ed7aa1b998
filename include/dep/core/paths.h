#pragma once
/// @file Where the shared Gazebo worlds live.

#include <filesystem>
#include <functional>
#include <string>

namespace dep {

/// The Gazebo worlds folder: $DEP_WORLDS_DIR if set and non-empty, else `fallback` (the build's
/// default, ../shared/worlds next to the source tree). The folder may not exist.
[[nodiscard]] std::filesystem::path worldsDir(const std::filesystem::path& fallback);

/// Replaces every `${NAME}` in `text` by the value of `vars[NAME]`; throws ConfigError naming
/// `where` for an unknown variable.
[[nodiscard]] std::string expandVariables(
    const std::string& text, const std::function<bool(const std::string&, std::string*)>& lookup,
    const std::string& where);

}  // namespace dep
