// Params files: YAML -> flat ParamSet (dotted keys, text values, lists, sources with line
// numbers), errors naming file and line, `--set` overrides, and the JSON text for metrics.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dep/core/config_error.h"
#include "dep/io/params_file.h"
#include "dep/planning/param_set.h"

namespace dep {
namespace {
namespace fs = std::filesystem;

// A file with `text` in a folder of its own per test.
fs::path writeFile(const std::string& text, const std::string& name = "params.yaml") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() /
      ("dep_test_params_" + std::string(info->test_suite_name()) + "_" + info->name());
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

std::string loadError(const std::string& text) {
  const fs::path f = writeFile(text);
  return errorOf([&] { (void)loadParamsFile(f); });
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string valueOf(const ParamSet& p, const std::string& key) {
  return p.peek(key).value_or("(absent)");
}

TEST(ParamsFile, NestedMapsBecomeDottedKeysWithLineSources) {
  const fs::path f = writeFile(
      "# tuning\n"                // 1
      "dep:\n"                    // 2
      "  gain:\n"                 // 3
      "    range_m: 3.5\n"        // 4
      "    fov_deg: 90\n"         // 5
      "  name: fast one\n"        // 6
      "\n"                        // 7
      "session.period_s: 0.25\n"  // 8
      "map: {resolution_m: 0.1, p_hit: 0.7}\n");
  const ParamSet p = loadParamsFile(f);
  EXPECT_EQ(p.keys(),
            (std::vector<std::string>{"dep.gain.fov_deg", "dep.gain.range_m", "dep.name",
                                      "map.p_hit", "map.resolution_m", "session.period_s"}));
  EXPECT_EQ(valueOf(p, "dep.gain.range_m"), "3.5");
  EXPECT_EQ(valueOf(p, "dep.name"), "fast one");
  EXPECT_EQ(p.source("dep.gain.range_m"), f.string() + ":4");
  EXPECT_EQ(p.source("dep.gain.fov_deg"), f.string() + ":5");
  EXPECT_EQ(p.source("dep.name"), f.string() + ":6");
  EXPECT_EQ(p.source("session.period_s"), f.string() + ":8");
  EXPECT_EQ(p.source("map.p_hit"), f.string() + ":9");
  double range = 0;
  int fov = 0;
  p.get("dep.gain.range_m", &range);
  p.get("dep.gain.fov_deg", &fov);
  EXPECT_EQ(range, 3.5);
  EXPECT_EQ(fov, 90);
  // sub() of a loaded set works as the planner factories use it.
  const ParamSet dep = p.sub("dep");
  EXPECT_EQ(dep.keys(), (std::vector<std::string>{"gain.fov_deg", "gain.range_m", "name"}));
}

TEST(ParamsFile, TypedGetterErrorsNameFileAndLine) {
  const fs::path f = writeFile("dep:\n  d_min_m: abc\n");
  const ParamSet p = loadParamsFile(f);
  double v = 0;
  const std::string e = errorOf([&] { p.get("dep.d_min_m", &v); });
  EXPECT_TRUE(contains(e, f.string() + ":2")) << e;
  EXPECT_TRUE(contains(e, "dep.d_min_m")) << e;
}

TEST(ParamsFile, ListsReadBackAsNumbers) {
  const ParamSet p =
      loadParamsFile(writeFile("flow: [1, 2.5, -3]\n"
                               "block:\n"
                               "  - 4\n"
                               "  - 5e-1\n"
                               "empty: []\n"
                               "words: [a, b]\n"));
  std::vector<double> flow, block, empty = {9.0};
  p.get("flow", &flow);
  p.get("block", &block);
  p.get("empty", &empty);
  EXPECT_EQ(flow, (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(block, (std::vector<double>{4, 0.5}));
  EXPECT_TRUE(empty.empty());
  EXPECT_EQ(valueOf(p, "words"), "[a, b]");
  std::vector<double> words;
  EXPECT_TRUE(contains(errorOf([&] { p.get("words", &words); }), "list of finite numbers"));
}

TEST(ParamsFile, BooleansAndQuotedTextKeepTheirText) {
  const ParamSet p = loadParamsFile(writeFile("a: true\nb: false\nc: \"null\"\nd: ''\n"));
  bool a = false, b = true;
  p.get("a", &a);
  p.get("b", &b);
  EXPECT_TRUE(a);
  EXPECT_FALSE(b);
  EXPECT_EQ(valueOf(p, "c"), "null");  // quoted: text, not a null value
  EXPECT_EQ(valueOf(p, "d"), "");
}

TEST(ParamsFile, OnlyCommentsGiveAnEmptySet) {
  EXPECT_TRUE(loadParamsFile(writeFile("# nothing here\n\n")).empty());
  EXPECT_TRUE(loadParamsFile(writeFile("")).empty());
  EXPECT_TRUE(loadParamsFile(writeFile("dep: {}\n")).empty());
}

TEST(ParamsFile, NullValuesAreErrorsAtTheirLine) {
  const std::string e1 = loadError("a: 1\nb:\nc: 2\n");
  EXPECT_TRUE(contains(e1, "params.yaml:2")) << e1;
  EXPECT_TRUE(contains(e1, "b: no value")) << e1;
  const std::string e2 = loadError("dep:\n  x: ~\n");
  EXPECT_TRUE(contains(e2, "params.yaml:2")) << e2;
  EXPECT_TRUE(contains(e2, "dep.x")) << e2;
  const std::string e3 = loadError("l: [1, null]\n");
  EXPECT_TRUE(contains(e3, "params.yaml:1")) << e3;
  EXPECT_TRUE(contains(e3, "l[1]")) << e3;
}

TEST(ParamsFile, DuplicateKeysNameBothLines) {
  const std::string e1 = loadError("a: 1\nb: 2\na: 3\n");
  EXPECT_TRUE(contains(e1, "params.yaml:3")) << e1;
  EXPECT_TRUE(contains(e1, "duplicate key a")) << e1;
  EXPECT_TRUE(contains(e1, "line 1")) << e1;
  // The same key spelled nested and dotted.
  const std::string e2 = loadError("dep:\n  gain:\n    range_m: 3\ndep.gain.range_m: 4\n");
  EXPECT_TRUE(contains(e2, "params.yaml:4")) << e2;
  EXPECT_TRUE(contains(e2, "duplicate key dep.gain.range_m")) << e2;
  EXPECT_TRUE(contains(e2, "line 3")) << e2;
  // Two maps of the same name.
  const std::string e3 = loadError("dep:\n  a: 1\ndep:\n  a: 2\n");
  EXPECT_TRUE(contains(e3, "params.yaml:4")) << e3;
}

TEST(ParamsFile, AKeyCannotBeBothValueAndGroup) {
  const std::string e = loadError("dep: 1\ndep.gain: 2\n");
  EXPECT_TRUE(contains(e, "params.yaml:2")) << e;
  EXPECT_TRUE(contains(e, "dep is already a value (line 1)")) << e;
}

TEST(ParamsFile, ListsOfMapsOrListsAreErrors) {
  const std::string e1 = loadError("a: 1\nl:\n  - x: 1\n");
  EXPECT_TRUE(contains(e1, "params.yaml:3")) << e1;
  EXPECT_TRUE(contains(e1, "l[0]")) << e1;
  EXPECT_TRUE(contains(e1, "got a map")) << e1;
  const std::string e2 = loadError("l: [[1, 2], 3]\n");
  EXPECT_TRUE(contains(e2, "got a list")) << e2;
  const std::string e3 = loadError("l: [\"1,2\", 3]\n");
  EXPECT_TRUE(contains(e3, "must not contain ','")) << e3;
}

TEST(ParamsFile, BadKeysAreErrors) {
  EXPECT_TRUE(contains(loadError("a b: 1\n"), "bad key \"a b\"")) << loadError("a b: 1\n");
  EXPECT_TRUE(contains(loadError("a..b: 1\n"), "bad key")) << loadError("a..b: 1\n");
  EXPECT_TRUE(contains(loadError("x:\n  [1, 2]: 3\n"), "params.yaml:2"));
}

TEST(ParamsFile, BadFilesNameTheFile) {
  const fs::path missing = fs::temp_directory_path() / "dep_test_params_no_such_file.yaml";
  const std::string e1 = errorOf([&] { (void)loadParamsFile(missing); });
  EXPECT_TRUE(contains(e1, missing.string())) << e1;
  EXPECT_TRUE(contains(e1, "not found")) << e1;
  const fs::path dir = writeFile("a: 1\n").parent_path();
  EXPECT_TRUE(contains(errorOf([&] { (void)loadParamsFile(dir); }), "folder"));
  // Malformed YAML: an unclosed flow list; the message carries a line number.
  const std::string e2 = loadError("a: 1\nb: [1, 2\nc: 3\n");
  EXPECT_TRUE(contains(e2, "params.yaml:")) << e2;
  EXPECT_TRUE(contains(e2, "invalid YAML")) << e2;
  const std::string e3 = loadError("a: 1\n  b: 2\n");
  EXPECT_TRUE(contains(e3, "params.yaml:2")) << e3;
  EXPECT_TRUE(contains(loadError("- 1\n- 2\n"), "top level")) << loadError("- 1\n- 2\n");
  EXPECT_TRUE(contains(loadError("just text\n"), "top level"));
  const std::string e4 = loadError("a: 1\n---\nb: 2\n");
  EXPECT_TRUE(contains(e4, "one YAML document")) << e4;
}

TEST(ParamOverride, SetsAndReplacesWithCommandLineSource) {
  ParamSet p = loadParamsFile(writeFile("dep:\n  range_m: 3\n"));
  applyParamOverride(p, "dep.range_m=4.5");
  applyParamOverride(p, " session.seed = 7 ");
  applyParamOverride(p, "dep.weights=1,2,3");
  applyParamOverride(p, "dep.expr=a=b");
  EXPECT_EQ(valueOf(p, "dep.range_m"), "4.5");
  EXPECT_EQ(p.source("dep.range_m"), "command line");
  EXPECT_EQ(valueOf(p, "session.seed"), "7");
  EXPECT_EQ(valueOf(p, "dep.expr"), "a=b");
  std::vector<double> w;
  p.get("dep.weights", &w);
  EXPECT_EQ(w, (std::vector<double>{1, 2, 3}));
  double r = 0;
  const std::string e = errorOf([&] {
    applyParamOverride(p, "dep.bad=x");
    p.get("dep.bad", &r);
  });
  EXPECT_TRUE(contains(e, "command line: dep.bad")) << e;
}

TEST(ParamOverride, MalformedItemsAreErrors) {
  ParamSet p;
  p.set("dep.gain.range_m", "3", "f.yaml:1");
  EXPECT_TRUE(contains(errorOf([&] { applyParamOverride(p, "dep.x"); }), "expected key=value"));
  EXPECT_TRUE(contains(errorOf([&] { applyParamOverride(p, "=3"); }), "bad key"));
  EXPECT_TRUE(contains(errorOf([&] { applyParamOverride(p, "a..b=3"); }), "bad key"));
  EXPECT_TRUE(contains(errorOf([&] { applyParamOverride(p, "a b=3"); }), "bad key"));
  EXPECT_TRUE(contains(errorOf([&] { applyParamOverride(p, "dep.x= "); }), "no value"));
  const std::string e1 = errorOf([&] { applyParamOverride(p, "dep.gain=2"); });
  EXPECT_TRUE(contains(e1, "--set \"dep.gain=2\"")) << e1;
  EXPECT_TRUE(contains(e1, "is a group")) << e1;
  const std::string e2 = errorOf([&] { applyParamOverride(p, "dep.gain.range_m.x=2"); });
  EXPECT_TRUE(contains(e2, "f.yaml:1")) << e2;
  EXPECT_EQ(p.keys().size(), 1u);  // nothing half-applied
}

nlohmann::json parsed(const ParamSet& p) { return nlohmann::json::parse(paramSetToJson(p)); }

TEST(ParamsJson, NestedTypedAndSorted) {
  ParamSet p;
  p.set("z.b", "2");
  p.set("z.a", "-0.5");
  p.set("a.flag", "true");
  p.set("a.off", "false");
  p.set("a.name", "fast one");
  p.set("a.list", "[1, 2.5, x, true]");
  p.set("a.csv", "1, 2");
  p.set("a.csv_words", "a, b");
  p.set("a.empty", "[]");
  p.set("a.big", "1e3");
  p.set("a.hex", "0x10");
  p.set("a.nan", "nan");
  p.set("a.huge", "123456789012345678901234");
  p.set("a.zeros", "007");
  p.set("a.half", ".5");
  const nlohmann::json expected = nlohmann::json::parse(R"({
    "a": {"big": 1000.0, "csv": [1, 2], "csv_words": "a, b", "empty": [], "flag": true,
          "hex": "0x10", "huge": 1.2345678901234568e23, "list": [1, 2.5, "x", true],
          "name": "fast one", "nan": "nan", "off": false, "zeros": "007", "half": 0.5},
    "z": {"a": -0.5, "b": 2}})");
  const nlohmann::json j = parsed(p);
  EXPECT_EQ(j, expected) << j.dump(2);
  EXPECT_TRUE(j["z"]["b"].is_number_integer());
  EXPECT_TRUE(j["a"]["big"].is_number_float());
  const std::string text = paramSetToJson(p);
  EXPECT_LT(text.find("\"a\""), text.find("\"z\""));
  EXPECT_LT(text.find("\"big\""), text.find("\"csv\""));
  EXPECT_EQ(paramSetToJson(ParamSet{}), "{}");
}

TEST(ParamsJson, EqualNumbersGiveIdenticalText) {
  ParamSet a, b;
  a.set("x.v", "0.1");
  b.set("x.v", "0.10");
  a.set("x.w", "[1.50, 2]");
  b.set("x.w", "[1.5,2]");
  EXPECT_EQ(paramSetToJson(a), paramSetToJson(b));
  EXPECT_EQ(paramSetToJson(a), paramSetToJson(a));
  EXPECT_NE(paramSetToJson(a).find("0.1"), std::string::npos);
}

TEST(ParamsJson, ValueAndGroupClashStaysFlat) {
  ParamSet p;
  p.set("a", "1");
  p.set("a.b", "2");
  p.set("c.d", "3");
  p.set("c.d.e.f", "4");
  const nlohmann::json expected =
      nlohmann::json::parse(R"({"a": 1, "a.b": 2, "c": {"d": 3, "d.e.f": 4}})");
  EXPECT_EQ(parsed(p), expected) << paramSetToJson(p);
}

TEST(ParamsJson, DoesNotMarkKeysUsed) {
  ParamSet p;
  p.set("dep.x", "1", "f.yaml:3");
  (void)paramSetToJson(p);
  EXPECT_TRUE(contains(errorOf([&] { p.requireAllUsed("dep"); }), "f.yaml:3: dep.x"));
}

// File -> ParamSet -> JSON; JSON is YAML too, so the JSON text loads back to the same values.
TEST(ParamsRoundTrip, FileToJsonAndBack) {
  const ParamSet first =
      loadParamsFile(writeFile("dep:\n"
                               "  gain: {range_m: 3.5, fov_deg: 90, enabled: true}\n"
                               "  weights: [0.5, 1, 2]\n"
                               "  name: \"fast one\"\n"
                               "  none: []\n"
                               "session:\n"
                               "  max_time_s: 600\n"
                               "  label: \"007\"\n"));
  const std::string json1 = paramSetToJson(first);
  const ParamSet second = loadParamsFile(writeFile(json1, "params.json"));
  EXPECT_EQ(second.keys(), first.keys());
  const std::string json2 = paramSetToJson(second);
  EXPECT_EQ(json2, json1);
  for (const char* k : {"dep.gain.range_m", "dep.gain.fov_deg", "session.max_time_s"}) {
    double a = 0, b = 1;
    first.get(k, &a);
    second.get(k, &b);
    EXPECT_EQ(a, b) << k;
  }
  std::vector<double> wa, wb;
  first.get("dep.weights", &wa);
  second.get("dep.weights", &wb);
  EXPECT_EQ(wa, wb);
  EXPECT_EQ(valueOf(second, "dep.name"), "fast one");
  bool enabled = false;
  second.get("dep.gain.enabled", &enabled);
  EXPECT_TRUE(enabled);
  // Leading zeros mark an identifier: "007" stays text through JSON and back.
  EXPECT_EQ(nlohmann::json::parse(json1)["session"]["label"], "007");
  EXPECT_EQ(valueOf(second, "session.label"), "007");
}

}  // namespace
}  // namespace dep
