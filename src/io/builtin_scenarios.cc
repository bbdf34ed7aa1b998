#include "dep/io/builtin_scenarios.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "embedded_scenarios.h"

namespace dep {

std::vector<BuiltinScenarioInfo> builtinScenarios() {
  std::vector<BuiltinScenarioInfo> out;
  for (const detail::EmbeddedScenario& s : detail::embeddedScenarios()) {
    BuiltinScenarioInfo info;
    info.name = s.name;
    const std::string text = s.text;
    // A scenario that needs the shared Gazebo worlds says so by referring to them.
    info.group = text.find("${DEP_WORLDS_DIR}") != std::string::npos ? "gazebo" : "builtin";
    try {
      const YAML::Node root = YAML::Load(text);
      if (root.IsMap() && root["description"] && root["description"].IsScalar()) {
        info.description = root["description"].as<std::string>();
      }
    } catch (const YAML::Exception&) {
      // A broken file still gets listed; loading it reports the error with its line.
    }
    out.push_back(std::move(info));
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.group != b.group ? a.group < b.group : a.name < b.name;
  });
  return out;
}

std::optional<std::string> builtinScenarioText(const std::string& name) {
  for (const detail::EmbeddedScenario& s : detail::embeddedScenarios()) {
    if (name == s.name) return std::string(s.text);
  }
  return std::nullopt;
}

}  // namespace dep
