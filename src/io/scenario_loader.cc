#include "dep/io/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "dep/core/config_error.h"
#include "dep/core/paths.h"
#include "dep/io/builtin_scenarios.h"
#include "dep/sim/gazebo_loader.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {
namespace {
namespace fs = std::filesystem;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kDistinctPoint_m = 1e-9;
// Ground-truth grids cover the bounds at map resolution; beyond this many voxels a typo (e.g. a
// resolution in millimetres) would exhaust memory instead of failing with a message.
constexpr double kMaxVoxels = 2e9;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string indexed(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

/// Compact one-line rendering of a node for messages ("[1, 0, 2]").
std::string show(const YAML::Node& n) {
  std::string s;
  if (!n.IsDefined() || n.IsNull()) {
    s = "null";
  } else if (n.IsScalar()) {
    s = n.Scalar();
  } else if (n.IsSequence()) {
    s = "[";
    for (std::size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + show(n[i]);
    s += "]";
  } else {
    s = "{";
    bool first = true;
    for (const auto& kv : n) {
      s += (first ? "" : ", ") + show(kv.first) + ": " + show(kv.second);
      first = false;
    }
    s += "}";
  }
  return s.size() > 120 ? s.substr(0, 117) + "..." : s;
}

std::string showVec(const Vec3& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

bool validName(const std::string& s, bool allow_dot) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
           (allow_dot && c == '.');
  });
}

enum class Sign { kAny, kPositive, kNonNegative };

const char* signText(Sign s) {
  switch (s) {
    case Sign::kPositive:
      return " > 0";
    case Sign::kNonNegative:
      return " >= 0";
    case Sign::kAny:
      break;
  }
  return "";
}

bool signOk(double v, Sign s) {
  switch (s) {
    case Sign::kPositive:
      return v > 0.0;
    case Sign::kNonNegative:
      return v >= 0.0;
    case Sign::kAny:
      break;
  }
  return true;
}

/// A person of a gazebo_world item, in the scenario frame, and who (if anyone) binds it.
struct WorldPerson {
  GazeboPerson person;
  std::string item;      // "geometry[2]"
  YAML::Node file_node;  // the item's `file` field, for messages
  std::string world_file;
  std::optional<std::size_t> bound_by;
};

/// Triangle range of a geometry item (or of one model of a Gazebo world) for messages.
struct Label {
  std::size_t first_triangle;
  std::string text;
};

/// Reads one scenario document; every message names the source, the line and the field path.
class ScenarioReader {
 public:
  ScenarioReader(std::string source, fs::path base_dir, const ScenarioLoadOptions& options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(options) {
    worlds_dir_ = options.worlds_dir.empty() ? worldsDir({}) : options.worlds_dir;
  }

  Scenario read(const std::string& yaml) {
    YAML::Node root;
    try {
      root = YAML::Load(yaml);
    } catch (const YAML::Exception& e) {
      const std::string line = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
      throw ConfigError(source_ + line, "invalid YAML: " + e.msg);
    }
    if (!root.IsMap()) {
      throw ConfigError(
          source_, "expected a map of scenario fields at the top level, got " +
                       (root.IsDefined() && !root.IsNull() ? show(root) : std::string("nothing")));
    }
    try {
      return readRoot(root);
    } catch (const YAML::Exception& e) {
      // Only reachable through a yaml-cpp invariant; still report it with a position.
      const std::string line = e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : "";
      throw ConfigError(source_ + line, e.msg);
    }
  }

 private:
  // ---- messages -------------------------------------------------------------------------------

  std::string where(const YAML::Node& n, const std::string& field) const {
    std::string w = source_;
    if (n.IsDefined() && n.Mark().line >= 0) w += ":" + std::to_string(n.Mark().line + 1);
    return field.empty() ? w : w + ": " + field;
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& field,
                         const std::string& message) const {
    throw ConfigError(where(n, field), message);
  }

  void warn(const std::string& message) {
    warnings_.push_back(message);
    options_.log.warn(message);
  }

  // ---- structure ------------------------------------------------------------------------------

  /// Checks that `n` is a map whose keys are all in `allowed`, each once.
  void checkFields(const YAML::Node& n, const std::string& path,
                   std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(n, path, "expected a map, got " + show(n));
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(kv.first, path, "field names must be strings");
      const std::string key = kv.first.Scalar();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end()) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, join(path, key), "unknown field (expected one of: " + list + ")");
      }
      if (!seen.insert(key).second) fail(kv.first, join(path, key), "field given twice");
    }
  }

  const YAML::Node require(const YAML::Node& map, const std::string& path,
                           const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, join(path, key), "required field is missing");
    return n;
  }

  // ---- values ---------------------------------------------------------------------------------

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a string, got " + show(n));
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& field, Sign sign = Sign::kAny) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      fail(n, field, std::string("expected a number") + signText(sign) + ", got " + show(n));
    }
    if (!std::isfinite(v)) {
      fail(n, field,
           std::string("expected a finite number") + signText(sign) + ", got " + n.Scalar());
    }
    if (!signOk(v, sign)) {
      fail(n, field, std::string("expected a number") + signText(sign) + ", got " + n.Scalar());
    }
    return v;
  }

  int integer(const YAML::Node& n, const std::string& field, int lo, int hi) const {
    double v = 0.0;
    const std::string expected = "expected an integer in [" + std::to_string(lo) + ", " +
                                 std::to_string(hi) + "], got " + show(n);
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v) ||
        v != std::floor(v) || v < lo || v > hi) {
      fail(n, field, expected);
    }
    return static_cast<int>(v);
  }

  /// A list of exactly `count` (or, if count_max > count, count..count_max) numbers.
  std::vector<double> numbers(const YAML::Node& n, const std::string& field, std::size_t count,
                              Sign sign, std::size_t count_max = 0) const {
    count_max = std::max(count, count_max);
    const std::string what = count == count_max
                                 ? std::to_string(count)
                                 : std::to_string(count) + " or " + std::to_string(count_max);
    const auto bad = [&](const char* finite) {
      fail(n, field,
           "expected " + what + " " + finite + "numbers" + signText(sign) + ", got " + show(n));
    };
    if (!n.IsSequence() || n.size() < count || n.size() > count_max) bad("");
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v = 0.0;
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v)) bad("");
      if (!std::isfinite(v)) bad("finite ");
      if (!signOk(v, sign)) bad("");
      out.push_back(v);
    }
    return out;
  }

  Vec3 vec3(const YAML::Node& n, const std::string& field, Sign sign = Sign::kAny) const {
    const auto v = numbers(n, field, 3, sign);
    return {v[0], v[1], v[2]};
  }

  Isometry3 pose(const YAML::Node& n, const std::string& field) const {
    if (!n) return Isometry3::Identity();
    checkFields(n, field, {"position", "rpy_deg"});
    const Vec3 p = n["position"] ? vec3(n["position"], join(field, "position")) : Vec3::Zero();
    const Vec3 rpy = n["rpy_deg"] ? vec3(n["rpy_deg"], join(field, "rpy_deg")) : Vec3::Zero();
    return makeIsometry(p, rpy * kDegToRad);
  }

  /// Expands ${DEP_WORLDS_DIR}/${SCENARIO_DIR} and resolves a relative path against the
  /// scenario's folder.
  fs::path path(const YAML::Node& n, const std::string& field) const {
    const std::string raw = text(n, field);
    const std::string at = where(n, field);
    const auto lookup = [&](const std::string& name, std::string* value) {
      if (name == "DEP_WORLDS_DIR") {
        if (worlds_dir_.empty()) {
          throw ConfigError(at,
                            "${DEP_WORLDS_DIR} is not set (set the DEP_WORLDS_DIR environment "
                            "variable or ScenarioLoadOptions::worlds_dir)");
        }
        *value = worlds_dir_.string();
        return true;
      }
      if (name == "SCENARIO_DIR") {
        if (base_dir_.empty()) {
          throw ConfigError(at, "${SCENARIO_DIR} has no meaning in a built-in scenario");
        }
        *value = base_dir_.string();
        return true;
      }
      return false;
    };
    fs::path p(expandVariables(raw, lookup, at));
    if (p.empty()) fail(n, field, "expected a file path, got an empty string");
    if (p.is_relative()) {
      if (base_dir_.empty()) {
        fail(n, field,
             "relative path \"" + raw +
                 "\" in a built-in scenario (use ${DEP_WORLDS_DIR} or an absolute path)");
      }
      p = base_dir_ / p;
    }
    return p.lexically_normal();
  }

  // ---- top level ------------------------------------------------------------------------------

  Scenario readRoot(const YAML::Node& root) {
    checkFields(root, "",
                {"name", "description", "bounds", "start", "geometry", "walkers", "robot", "sensor",
                 "map_resolution_m"});
    Scenario s;
    s.source = source_;
    const YAML::Node name = require(root, "", "name");
    s.name = text(name, "name");
    if (!validName(s.name, false)) {
      fail(name, "name", "expected letters, digits, '_' or '-', got \"" + s.name + "\"");
    }
    if (root["description"]) s.description = text(root["description"], "description");

    const YAML::Node bounds = require(root, "", "bounds");
    checkFields(bounds, "bounds", {"min", "max"});
    s.bounds.min = vec3(require(bounds, "bounds", "min"), "bounds.min");
    s.bounds.max = vec3(require(bounds, "bounds", "max"), "bounds.max");
    if (!(s.bounds.min.array() < s.bounds.max.array()).all()) {
      fail(bounds, "bounds",
           "min must be < max on every axis, got min " + showVec(s.bounds.min) + ", max " +
               showVec(s.bounds.max));
    }

    const YAML::Node start = require(root, "", "start");
    checkFields(start, "start", {"position", "yaw_deg"});
    const YAML::Node start_position = require(start, "start", "position");
    s.start.position_m = vec3(start_position, "start.position");
    if (start["yaw_deg"]) {
      s.start.yaw_rad = wrapAngle(number(start["yaw_deg"], "start.yaw_deg") * kDegToRad);
    }

    const YAML::Node geometry = require(root, "", "geometry");
    readGeometry(geometry, &s.world.static_mesh);

    if (root["robot"]) readRobot(root["robot"], &s.robot);
    if (root["sensor"]) readSensor(root["sensor"], &s.sensor);
    if (root["map_resolution_m"]) {
      s.map_resolution_m = number(root["map_resolution_m"], "map_resolution_m", Sign::kPositive);
      const Vec3 cells = s.bounds.size() / s.map_resolution_m;
      if (cells.prod() > kMaxVoxels) {
        fail(root["map_resolution_m"], "map_resolution_m",
             "too fine for the bounds: " + std::to_string(static_cast<long long>(cells.prod())) +
                 " voxels (at most 2e9)");
      }
    }
    s.world.walkers = readWalkers(root["walkers"], &s.world.static_mesh);

    // ---- cross-field checks ----
    if (s.world.static_mesh.empty()) {
      fail(geometry, "geometry",
           "the world has no triangles after loading (" + std::to_string(geometry.size()) +
               " items)");
    }
    if (!s.bounds.contains(s.start.position_m)) {
      fail(start_position, "start.position",
           showVec(s.start.position_m) + " is outside the bounds " + showVec(s.bounds.min) + ".." +
               showVec(s.bounds.max));
    }
    const Aabb robot_box = Aabb::fromCenterSize(s.start.position_m, s.robot.size_m);
    if (const auto t = firstTriangleInBox(s.world.static_mesh, robot_box)) {
      fail(start_position, "start.position",
           "the robot box (" + showVec(s.robot.size_m) + " m) at " + showVec(s.start.position_m) +
               " intersects the world geometry (" + labelOf(*t) +
               "); move the start into free space");
    }
    if (pointInsideSolid(s.world.static_mesh, s.start.position_m)) {
      fail(start_position, "start.position",
           showVec(s.start.position_m) +
               " is inside a solid obstacle of the world geometry; move the start into free space");
    }
    for (const WalkerSpec& w : s.world.walkers) {
      const Vec3& p = w.waypoints_m.front();
      const Vec3 half(0.5 * w.size_m.x(), 0.5 * w.size_m.y(), 0.0);
      const Aabb body(p - half, p + half + Vec3(0, 0, w.size_m.z()));
      if (body.intersects(robot_box)) {
        fail(start_position, "start.position",
             "the robot box at the start overlaps walker '" + w.name + "' at its first waypoint " +
                 showVec(p));
      }
    }
    s.world.warnings = warnings_;
    return s;
  }

  std::string labelOf(std::size_t triangle) const {
    std::string text = "triangle " + std::to_string(triangle);
    for (const Label& l : labels_) {
      if (l.first_triangle <= triangle) text = l.text;
    }
    return text;
  }

  // ---- geometry -------------------------------------------------------------------------------

  void readGeometry(const YAML::Node& list, TriangleMesh* mesh) {
    if (!list.IsSequence()) fail(list, "geometry", "expected a list of geometry items");
    static constexpr const char* kKinds[] = {"box",   "cylinder", "sphere",
                                             "plane", "mesh",     "gazebo_world"};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string at = indexed("geometry", i);
      checkFields(item, at, {"name", "box", "cylinder", "sphere", "plane", "mesh", "gazebo_world"});
      std::string kind;
      for (const char* k : kKinds) {
        if (!item[k]) continue;
        if (!kind.empty()) {
          fail(item, at,
               "expected exactly one geometry kind, got both '" + kind + "' and '" + k + "'");
        }
        kind = k;
      }
      if (kind.empty()) {
        fail(item, at,
             "expected one of the geometry kinds box, cylinder, sphere, plane, mesh, gazebo_world");
      }
      std::string label = at + " (" + kind;
      if (item["name"]) label += " '" + text(item["name"], join(at, "name")) + "'";
      label += ")";
      labels_.push_back({mesh->triangleCount(), label});
      const YAML::Node g = item[kind];
      const std::string field = join(at, kind);
      if (kind == "box") {
        checkFields(g, field, {"size", "pose"});
        const Vec3 size = vec3(require(g, field, "size"), join(field, "size"), Sign::kPositive);
        mesh->append(makeBoxMesh(size), pose(g["pose"], join(field, "pose")));
      } else if (kind == "cylinder") {
        checkFields(g, field, {"radius", "length", "pose"});
        const double r =
            number(require(g, field, "radius"), join(field, "radius"), Sign::kPositive);
        const double l =
            number(require(g, field, "length"), join(field, "length"), Sign::kPositive);
        mesh->append(makeCylinderMesh(r, l), pose(g["pose"], join(field, "pose")));
      } else if (kind == "sphere") {
        checkFields(g, field, {"radius", "pose"});
        const double r =
            number(require(g, field, "radius"), join(field, "radius"), Sign::kPositive);
        mesh->append(makeSphereMesh(r), pose(g["pose"], join(field, "pose")));
      } else if (kind == "plane") {
        checkFields(g, field, {"size", "pose"});
        const auto size =
            numbers(require(g, field, "size"), join(field, "size"), 2, Sign::kPositive);
        mesh->append(makePlaneMesh(Vec3::UnitZ(), size[0], size[1]),
                     pose(g["pose"], join(field, "pose")));
      } else if (kind == "mesh") {
        readMesh(g, field, mesh);
      } else {
        readGazeboWorld(g, field, at, mesh);
      }
    }
  }

  void readMesh(const YAML::Node& g, const std::string& field, TriangleMesh* mesh) {
    checkFields(g, field, {"file", "scale", "pose"});
    const YAML::Node file_node = require(g, field, "file");
    const fs::path file = path(file_node, join(field, "file"));
    const Vec3 scale =
        g["scale"] ? vec3(g["scale"], join(field, "scale"), Sign::kPositive) : Vec3::Ones();
    const Isometry3 T = pose(g["pose"], join(field, "pose"));
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      const std::string message =
          where(file_node, join(field, "file")) + ": mesh file not found: " + file.string();
      if (options_.strict) throw ConfigError(message + " (strict mode)");
      warn(message + " (skipped)");
      return;
    }
    try {
      mesh->append(loadMeshFile(file), T, scale);
    } catch (const ConfigError& e) {
      fail(file_node, join(field, "file"), e.what());
    }
  }

  void readGazeboWorld(const YAML::Node& g, const std::string& field, const std::string& item,
                       TriangleMesh* mesh) {
    checkFields(g, field, {"file", "model_paths", "exclude_models", "pose"});
    const YAML::Node file_node = require(g, field, "file");
    const fs::path file = path(file_node, join(field, "file"));
    GazeboLoadOptions opts;
    opts.strict = options_.strict;
    if (const YAML::Node mp = g["model_paths"]) {
      if (!mp.IsSequence()) fail(mp, join(field, "model_paths"), "expected a list of folders");
      for (std::size_t k = 0; k < mp.size(); ++k) {
        opts.model_paths.push_back(path(mp[k], indexed(join(field, "model_paths"), k)));
      }
    } else {
      opts.model_paths.push_back((file.parent_path() / ".." / "models").lexically_normal());
      if (!worlds_dir_.empty()) opts.model_paths.push_back(worlds_dir_ / "models");
    }
    if (const YAML::Node ex = g["exclude_models"]) {
      if (!ex.IsSequence()) fail(ex, join(field, "exclude_models"), "expected a list of names");
      opts.excluded_models.clear();
      for (std::size_t k = 0; k < ex.size(); ++k) {
        opts.excluded_models.push_back(text(ex[k], indexed(join(field, "exclude_models"), k)));
      }
    }
    const Isometry3 T = pose(g["pose"], join(field, "pose"));
    GazeboWorld world;
    try {
      world = loadGazeboWorld(file, opts);
    } catch (const ConfigError& e) {
      fail(file_node, join(field, "file"), e.what());
    }
    for (const std::string& w : world.warnings) warn(where(file_node, field) + ": " + w);
    const std::size_t base = mesh->triangleCount();
    for (const GazeboModelInfo& m : world.models) {
      labels_.push_back(
          {base + m.first_triangle,
           item + " (gazebo_world " + file.filename().string() + ", model '" + m.name + "')"});
    }
    mesh->append(world.static_mesh, T);
    for (GazeboPerson& p : world.people) {
      p.position_m = T * p.position_m;
      for (Vec3& wp : p.walker.waypoints_m) wp = T * wp;
      people_.push_back({std::move(p), item, file_node, file.string(), std::nullopt});
    }
  }

  // ---- robot and sensor -----------------------------------------------------------------------

  void readRobot(const YAML::Node& n, RobotParams* r) const {
    checkFields(
        n, "robot",
        {"size", "max_speed_mps", "max_yaw_rate_radps", "max_accel_mps2", "max_yaw_accel_radps2"});
    if (n["size"]) r->size_m = vec3(n["size"], "robot.size", Sign::kPositive);
    const auto get = [&](const char* key, double* v) {
      if (n[key]) *v = number(n[key], join("robot", key), Sign::kPositive);
    };
    get("max_speed_mps", &r->max_speed_mps);
    get("max_yaw_rate_radps", &r->max_yaw_rate_radps);
    get("max_accel_mps2", &r->max_accel_mps2);
    get("max_yaw_accel_radps2", &r->max_yaw_accel_radps2);
  }

  void readSensor(const YAML::Node& n, CameraParams* c) const {
    checkFields(n, "sensor",
                {"preset", "width_px", "height_px", "rate_hz", "hfov_deg", "vfov_deg", "range_m",
                 "noise_stddev_m", "mount_offset_m"});
    // The preset first, whatever the key order: the other fields override it.
    if (n["preset"]) {
      const std::string preset = text(n["preset"], "sensor.preset");
      if (preset == "paper") {
        *c = CameraParams::paper();
      } else if (preset == "default") {
        *c = CameraParams();
      } else {
        fail(n["preset"], "sensor.preset", "expected default or paper, got \"" + preset + "\"");
      }
    }
    if (n["width_px"]) c->width_px = integer(n["width_px"], "sensor.width_px", 1, 8192);
    if (n["height_px"]) c->height_px = integer(n["height_px"], "sensor.height_px", 1, 8192);
    if (n["rate_hz"]) c->rate_hz = number(n["rate_hz"], "sensor.rate_hz", Sign::kPositive);
    for (const char* key : {"hfov_deg", "vfov_deg"}) {
      if (!n[key]) continue;
      const double v = number(n[key], join("sensor", key));
      if (v < 1.0 || v > 179.0) {
        fail(n[key], join("sensor", key), "expected a number in [1, 179], got " + n[key].Scalar());
      }
      (std::string(key) == "hfov_deg" ? c->hfov_deg : c->vfov_deg) = v;
    }
    if (n["range_m"]) c->range_m = number(n["range_m"], "sensor.range_m", Sign::kPositive);
    if (n["noise_stddev_m"]) {
      c->noise_stddev_m = number(n["noise_stddev_m"], "sensor.noise_stddev_m", Sign::kNonNegative);
    }
    if (n["mount_offset_m"]) c->mount_offset_m = vec3(n["mount_offset_m"], "sensor.mount_offset_m");
    c->validate(where(n, "sensor"));
  }

  // ---- walkers --------------------------------------------------------------------------------

  std::vector<Vec3> waypoints(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() < 2) {
      fail(n, field, "expected a list of at least 2 points [x, y] or [x, y, z], got " + show(n));
    }
    std::vector<Vec3> out;
    for (std::size_t k = 0; k < n.size(); ++k) {
      const auto v = numbers(n[k], indexed(field, k), 2, Sign::kAny, 3);
      out.emplace_back(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
    }
    return out;
  }

  /// The route must have no zero-length leg: consecutive waypoints distinct and, for a loop, the
  /// last distinct from the first (the loop closes itself).
  void checkRoute(const WalkerSpec& w, const YAML::Node& n, const std::string& field) const {
    const auto& p = w.waypoints_m;
    for (std::size_t k = 1; k < p.size(); ++k) {
      if ((p[k] - p[k - 1]).norm() <= kDistinctPoint_m) {
        fail(n, field,
             "waypoints " + std::to_string(k - 1) + " and " + std::to_string(k) +
                 " are the same point " + showVec(p[k]) +
                 " (consecutive waypoints must be distinct)");
      }
    }
    if (w.mode == WalkerPathMode::kLoop && p.size() > 2 &&
        (p.back() - p.front()).norm() <= kDistinctPoint_m) {
      fail(n, field,
           "in mode loop the last waypoint must differ from the first (the loop closes itself)");
    }
  }

  std::vector<WalkerSpec> readWalkers(const YAML::Node& list, TriangleMesh* mesh) {
    std::vector<WalkerSpec> own;  // walkers that are not Gazebo people, in file order
    std::vector<std::optional<WalkerSpec>> bound(people_.size());
    if (list) {
      if (!list.IsSequence()) fail(list, "walkers", "expected a list of walkers");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node n = list[i];
        const std::string at = indexed("walkers", i);
        checkFields(n, at,
                    {"name", "model", "waypoints", "mode", "speed_mps", "turn_rate_radps", "size",
                     "behaviour", "yield_radius_m", "start_delay_s"});
        WalkerSpec w;
        std::optional<std::size_t> person;
        if (n["model"]) {
          person = findPerson(n["model"], join(at, "model"), i);
          w = people_[*person].person.walker;
        }
        if (n["name"]) {
          w.name = text(n["name"], join(at, "name"));
          if (!validName(w.name, true)) {
            fail(n["name"], join(at, "name"),
                 "expected letters, digits, '_', '-' or '.', got \"" + w.name + "\"");
          }
        } else if (!person) {
          fail(n, join(at, "name"), "required field is missing (or give 'model')");
        }
        if (n["waypoints"]) {
          w.waypoints_m = waypoints(n["waypoints"], join(at, "waypoints"));
        } else if (!person || !people_[*person].person.has_path) {
          fail(n, join(at, "waypoints"),
               person ? "required: person '" + people_[*person].person.name +
                            "' has no path in its world"
                      : std::string("required field is missing"));
        }
        if (n["mode"]) {
          const std::string mode = text(n["mode"], join(at, "mode"));
          if (mode == "loop") {
            w.mode = WalkerPathMode::kLoop;
          } else if (mode == "back_and_forth") {
            w.mode = WalkerPathMode::kBackAndForth;
          } else {
            fail(n["mode"], join(at, "mode"),
                 "expected loop or back_and_forth, got \"" + mode + "\"");
          }
        }
        if (n["speed_mps"]) {
          w.speed_mps = number(n["speed_mps"], join(at, "speed_mps"), Sign::kPositive);
        }
        if (n["turn_rate_radps"]) {
          w.turn_rate_radps =
              number(n["turn_rate_radps"], join(at, "turn_rate_radps"), Sign::kNonNegative);
        }
        if (n["size"]) w.size_m = vec3(n["size"], join(at, "size"), Sign::kPositive);
        if (n["behaviour"]) {
          const std::string b = text(n["behaviour"], join(at, "behaviour"));
          if (b == "ignore") {
            w.behaviour = WalkerBehaviour::kIgnore;
          } else if (b == "yield") {
            w.behaviour = WalkerBehaviour::kYield;
          } else {
            fail(n["behaviour"], join(at, "behaviour"),
                 "expected ignore or yield, got \"" + b + "\"");
          }
        }
        if (n["yield_radius_m"]) {
          w.yield_radius_m =
              number(n["yield_radius_m"], join(at, "yield_radius_m"), Sign::kPositive);
        }
        if (n["start_delay_s"]) {
          w.start_delay_s =
              number(n["start_delay_s"], join(at, "start_delay_s"), Sign::kNonNegative);
        }
        checkRoute(w, n["waypoints"] ? n["waypoints"] : n["model"], join(at, "waypoints"));
        names_.emplace_back(w.name, n);
        if (person) {
          bound[*person] = std::move(w);
        } else {
          own.push_back(std::move(w));
        }
      }
    }
    // Order: the Gazebo people in world order (bound or as the world gives them), then the
    // scenario's own walkers in file order.
    std::vector<WalkerSpec> out;
    for (std::size_t k = 0; k < people_.size(); ++k) {
      const GazeboPerson& p = people_[k].person;
      if (bound[k]) {
        out.push_back(*bound[k]);
      } else if (p.has_path) {
        checkRoute(p.walker, people_[k].file_node,
                   people_[k].item + ".gazebo_world (person '" + p.name + "')");
        out.push_back(p.walker);
      } else {
        // Gazebo would show this person standing still: a static obstacle, not a walker.
        labels_.push_back({mesh->triangleCount(), people_[k].item + " (person '" + p.name + "')"});
        const Vec3 base = p.position_m + Vec3(0, 0, 0.5 * p.walker.size_m.z());
        mesh->append(makeBoxMesh(p.walker.size_m), Isometry3(Eigen::Translation3d(base)));
        warn(where(people_[k].file_node, people_[k].item) + ": person '" + p.name + "' of " +
             people_[k].world_file +
             " has no path in its world and no walkers entry binds it (model: " + p.name +
             "): it stands at " + showVec(p.position_m) + " as a static proxy box");
      }
    }
    for (WalkerSpec& w : own) out.push_back(std::move(w));
    checkUniqueNames(out, list);
    return out;
  }

  std::size_t findPerson(const YAML::Node& n, const std::string& field, std::size_t walker) {
    const std::string model = text(n, field);
    for (std::size_t k = 0; k < people_.size(); ++k) {
      if (people_[k].person.name != model) continue;
      if (people_[k].bound_by) {
        fail(n, field,
             "person '" + model + "' is already bound by walkers[" +
                 std::to_string(*people_[k].bound_by) + "]");
      }
      people_[k].bound_by = walker;
      return k;
    }
    std::string list;
    for (const WorldPerson& p : people_) list += (list.empty() ? "" : ", ") + p.person.name;
    fail(n, field,
         "no person named '" + model + "' in the scenario's Gazebo worlds (" +
             (people_.empty() ? std::string("they have no people") : "people: " + list) + ")");
  }

  void checkUniqueNames(const std::vector<WalkerSpec>& walkers, const YAML::Node& list) const {
    std::set<std::string> seen;
    for (const WalkerSpec& w : walkers) {
      if (seen.insert(w.name).second) continue;
      // Point at the scenario entry that repeats the name (the second one if two entries share
      // it; else the one clashing with a Gazebo person).
      const YAML::Node* at = nullptr;
      int seen_here = 0;
      for (const auto& [name, node] : names_) {
        if (name != w.name) continue;
        if (seen_here++ < 2) at = &node;
      }
      if (at) fail(*at, "walkers", "duplicate walker name '" + w.name + "'");
      fail(list, "walkers", "duplicate walker name '" + w.name + "'");
    }
  }

  std::string source_;
  fs::path base_dir_;
  const ScenarioLoadOptions& options_;
  fs::path worlds_dir_;
  std::vector<std::string> warnings_;
  std::vector<Label> labels_;
  std::vector<WorldPerson> people_;
  std::vector<std::pair<std::string, YAML::Node>> names_;
};

bool looksLikePath(const std::string& s) {
  const fs::path p(s);
  return s.find('/') != std::string::npos || p.extension() == ".yaml" || p.extension() == ".yml";
}

}  // namespace

Scenario loadScenarioText(const std::string& yaml, const std::string& source_name,
                          const fs::path& base_dir, const ScenarioLoadOptions& options) {
  return ScenarioReader(source_name, base_dir, options).read(yaml);
}

Scenario loadScenarioFile(const fs::path& file, const ScenarioLoadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ConfigError(file.string(), "scenario file not found");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), "cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return loadScenarioText(text.str(), file.string(), fs::absolute(file).parent_path(), options);
}

Scenario loadScenario(const std::string& name_or_path, const ScenarioLoadOptions& options) {
  if (!looksLikePath(name_or_path)) {
    if (const auto text = builtinScenarioText(name_or_path)) {
      return loadScenarioText(*text, "builtin:" + name_or_path, {}, options);
    }
  }
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return loadScenarioFile(name_or_path, options);
  std::string names;
  for (const BuiltinScenarioInfo& b : builtinScenarios()) {
    names += (names.empty() ? "" : ", ") + b.name;
  }
  throw ConfigError(name_or_path, "no such scenario: not a built-in name (" +
                                      (names.empty() ? std::string("none") : names) +
                                      ") and not a file");
}

}  // namespace dep
