#pragma once
/// @file File helpers that never leave a half-written file behind.

#include <filesystem>
#include <string>
#include <string_view>

namespace dep {

/// Writes `content` to `path` through a temporary file in the same folder and an atomic rename, so
/// readers see either the old file or the whole new one. Creates missing parent folders. Throws
/// ConfigError naming the path on failure (and removes the temporary).
void writeFileAtomic(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file; throws ConfigError naming the path if it cannot be read.
[[nodiscard]] std::string readFile(const std::filesystem::path& path);

}  // namespace dep
