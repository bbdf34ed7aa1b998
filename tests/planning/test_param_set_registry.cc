// ParamSet (typed getters, error messages naming source and key, unused-key detection) and
// PlannerRegistry (explicit registration, unknown names listed).

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "dep/core/config_error.h"
#include "dep/planning/param_set.h"
#include "dep/planning/planner_registry.h"

namespace dep {
namespace {

// The message of the ConfigError `fn` throws ("" if none).
template <class Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(ParamSet, TypedGettersParseGoodText) {
  ParamSet p;
  p.set("d", " 2.5", "f.yaml:1");
  p.set("i", "-7", "f.yaml:2");
  p.set("i2", "3.0", "f.yaml:3");
  p.set("b1", "true");
  p.set("b0", "0");
  p.set("s", "hello world");
  p.set("l", "[1, 2.5, -3]");
  p.set("l2", "4,5");
  double d = 0;
  int i = 0, i2 = 0;
  bool b1 = false, b0 = true;
  std::string s;
  std::vector<double> l, l2;
  p.get("d", &d);
  p.get("i", &i);
  p.get("i2", &i2);
  p.get("b1", &b1);
  p.get("b0", &b0);
  p.get("s", &s);
  p.get("l", &l);
  p.get("l2", &l2);
  EXPECT_EQ(d, 2.5);
  EXPECT_EQ(i, -7);
  EXPECT_EQ(i2, 3);
  EXPECT_TRUE(b1);
  EXPECT_FALSE(b0);
  EXPECT_EQ(s, "hello world");
  EXPECT_EQ(l, (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(l2, (std::vector<double>{4.0, 5.0}));
  EXPECT_NO_THROW(p.requireAllUsed("test"));
  // A missing key leaves the default alone.
  double keep = 9.0;
  p.get("absent", &keep);
  EXPECT_EQ(keep, 9.0);
}

TEST(ParamSet, TypedGettersRejectBadTextNamingSourceAndKey) {
  ParamSet p;
  p.set("dep.x", "abc", "params.yaml:12");
  p.set("dep.trail", "1.5x", "params.yaml:13");
  p.set("dep.nan", "nan", "params.yaml:14");
  p.set("dep.inf", "inf", "params.yaml:15");
  p.set("dep.empty", "", "params.yaml:16");
  p.set("dep.frac", "1.5", "params.yaml:17");
  p.set("dep.huge", "3e10", "params.yaml:18");
  p.set("dep.yes", "yes", "params.yaml:19");
  p.set("dep.list", "[1, a]", "params.yaml:20");
  p.set("dep.hole", "1,,2", "params.yaml:21");
  double d = 0;
  int i = 0;
  bool b = false;
  std::vector<double> l;
  const struct {
    std::string key, where;
    std::function<void()> get;
  } cases[] = {
      {"dep.x", "params.yaml:12", [&] { p.get("dep.x", &d); }},
      {"dep.trail", "params.yaml:13", [&] { p.get("dep.trail", &d); }},
      {"dep.nan", "params.yaml:14", [&] { p.get("dep.nan", &d); }},
      {"dep.inf", "params.yaml:15", [&] { p.get("dep.inf", &d); }},
      {"dep.empty", "params.yaml:16", [&] { p.get("dep.empty", &d); }},
      {"dep.frac", "params.yaml:17", [&] { p.get("dep.frac", &i); }},
      {"dep.huge", "params.yaml:18", [&] { p.get("dep.huge", &i); }},
      {"dep.yes", "params.yaml:19", [&] { p.get("dep.yes", &b); }},
      {"dep.list", "params.yaml:20", [&] { p.get("dep.list", &l); }},
      {"dep.hole", "params.yaml:21", [&] { p.get("dep.hole", &l); }},
  };
  for (const auto& c : cases) {
    const std::string msg = errorOf(c.get);
    EXPECT_TRUE(contains(msg, c.where)) << c.key << ": " << msg;
    EXPECT_TRUE(contains(msg, c.key)) << c.key << ": " << msg;
  }
  // Failed reads leave the targets untouched.
  EXPECT_EQ(d, 0.0);
  EXPECT_EQ(i, 0);
  EXPECT_TRUE(l.empty());
}

TEST(ParamSet, UnknownParametersAreReportedWithSourceAndKey) {
  ParamSet p;
  p.set("dep.d_min_m", "0.8", "params.yaml:12");
  p.set("dep.d_mni_m", "0.9", "params.yaml:13");
  p.set("dep.lambda", "0.5", "params.yaml:14");
  double d = 0, lambda = 0;
  p.get("dep.d_min_m", &d);
  const std::string msg = errorOf([&] { p.requireAllUsed("planner dep"); });
  EXPECT_TRUE(contains(msg, "planner dep")) << msg;
  EXPECT_TRUE(contains(msg, "params.yaml:13: dep.d_mni_m")) << msg;
  EXPECT_TRUE(contains(msg, "params.yaml:14: dep.lambda")) << msg;
  EXPECT_FALSE(contains(msg, "d_min_m")) << msg;
  p.get("dep.lambda", &lambda);
  EXPECT_TRUE(contains(errorOf([&] { p.requireAllUsed("x"); }), "d_mni_m"));
}

TEST(ParamSet, SubKeepsSourcesAndStripsThePrefix) {
  ParamSet p;
  p.set("dep.a", "1", "f.yaml:1");
  p.set("dep.b.c", "2", "f.yaml:2");
  p.set("depx.a", "3", "f.yaml:3");
  p.set("aep.a", "4", "f.yaml:4");
  const ParamSet s = p.sub("dep");
  EXPECT_EQ(s.keys(), (std::vector<std::string>{"a", "b.c"}));
  EXPECT_TRUE(s.has("a"));
  EXPECT_FALSE(s.has("dep.a"));
  const std::string msg = errorOf([&] { s.requireAllUsed("dep"); });
  // Messages name the full key, as the user wrote it.
  EXPECT_TRUE(contains(msg, "f.yaml:1: dep.a")) << msg;
  EXPECT_TRUE(contains(msg, "f.yaml:2: dep.b.c")) << msg;
  const std::string nested = errorOf([&] { s.sub("b").requireAllUsed("dep.b"); });
  EXPECT_TRUE(contains(nested, "f.yaml:2: dep.b.c")) << nested;
  EXPECT_TRUE(p.sub("none").empty());
}

// A do-nothing planner for the registry.
class StubPlanner : public ExplorationPlanner {
 public:
  explicit StubPlanner(double v) : v_(v) {}
  std::string name() const override { return "stub"; }
  void setup(const PlanningContext&) override {}
  PlanningResult plan(const PlanningRequest&, const TerminationCondition&) override {
    PlanningResult r;
    r.message = std::to_string(v_);
    return r;
  }
  void clear() override {}
  void plannerData(PlannerData&) const override {}
  PlannerSpecs specs() const override { return {}; }

 private:
  double v_;
};

TEST(PlannerRegistry, CreatesByNameAndListsNamesForUnknownOnes) {
  PlannerRegistry reg;
  reg.add("stub", "a test planner", [](const ParamSet& params) {
    double v = 1.0;
    params.get("v", &v);
    params.requireAllUsed("planner stub");
    return std::make_unique<StubPlanner>(v);
  });
  reg.add("alpha", "another", [](const ParamSet&) { return std::make_unique<StubPlanner>(0); });
  EXPECT_THROW(reg.add("stub", "again", nullptr), std::logic_error);
  EXPECT_TRUE(reg.has("stub"));
  EXPECT_FALSE(reg.has("dep"));
  const auto list = reg.list();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].first, "alpha");  // name order
  EXPECT_EQ(list[1], (std::pair<std::string, std::string>{"stub", "a test planner"}));

  ParamSet params;
  params.set("v", "2.5", "p.yaml:3");
  auto planner = reg.create("stub", params);
  ASSERT_NE(planner, nullptr);
  EXPECT_EQ(planner->name(), "stub");
  EXPECT_EQ(planner->plan(PlanningRequest{}, TerminationCondition{}).message, std::to_string(2.5));

  const std::string unknown = errorOf([&] { (void)reg.create("rh-nbv", ParamSet{}); });
  EXPECT_TRUE(contains(unknown, "rh-nbv")) << unknown;
  EXPECT_TRUE(contains(unknown, "alpha")) << unknown;
  EXPECT_TRUE(contains(unknown, "stub")) << unknown;

  // A factory's parameter errors reach the caller.
  params.set("typo", "1", "p.yaml:4");
  const std::string bad = errorOf([&] { (void)reg.create("stub", params); });
  EXPECT_TRUE(contains(bad, "p.yaml:4: typo")) << bad;
}

TEST(TerminationCondition, FiresAsTold) {
  EXPECT_FALSE(TerminationCondition{}());
  bool flag = false;
  const TerminationCondition c([&flag] { return flag; });
  EXPECT_FALSE(c());
  flag = true;
  EXPECT_TRUE(c());
  EXPECT_TRUE(TerminationCondition::cpuBudget(0.0)());
  EXPECT_FALSE(TerminationCondition::cpuBudget(1e6)());
  EXPECT_STREQ(toString(PlanningStatus::kNoSafePath), "no_safe_path");
}

}  // namespace
}  // namespace dep
