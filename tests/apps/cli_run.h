#pragma once
// Runs the `dep` executable (DEP_CLI_PATH, set by the test's CMake target) as a user would, for
// the CLI tests.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace dep::cli_test {

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline Result run(const std::string& args) {
  const std::string cmd = std::string(DEP_CLI_PATH) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// An empty scratch path `name` under the temporary folder's `suite` folder (removed if present).
inline std::filesystem::path scratch(const std::string& suite, const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / suite / name;
  std::filesystem::remove_all(p);
  return p;
}

}  // namespace dep::cli_test
