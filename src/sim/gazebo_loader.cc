#include "dep/sim/gazebo_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "dep/core/config_error.h"

namespace dep {
namespace fs = std::filesystem;

Aabb GazeboWorld::boundsExcluding(const std::vector<std::string>& model_names) const {
  Aabb box;
  for (const GazeboModelInfo& m : models) {
    if (std::find(model_names.begin(), model_names.end(), m.name) != model_names.end()) continue;
    box.extend(m.bounds);
  }
  return box;
}

TriangleMesh loadMeshFile(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ConfigError(file.string(), "mesh file not found");
  Assimp::Importer importer;
  // Gazebo classic's COLLADA loader never reads <up_axis> (gazebo-classic issue #1305): Z_UP
  // meshes must not be rotated, Y_UP meshes are rotated by their SDF visual pose instead.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // SketchUp exports keep edges as line primitives; they would inflate the extent (the cafe's
  // lines reach x = 27 m). Points are dropped for the same reason.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_LINE | aiPrimitiveType_POINT);
  // <unit meter> is applied by assimp's COLLADA importer itself (Gazebo does mesh->Scale(meter)).
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw ConfigError(file.string(), std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  TriangleMesh out;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    if ((m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      out.vertices.emplace_back(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (const Vec3f& v : out.vertices) {
    if (!v.allFinite()) throw ConfigError(file.string(), "mesh has non-finite vertex coordinates");
  }
  return out;
}

namespace {

constexpr int kMaxIncludeDepth = 16;
constexpr double kNumberTolerance = 1e-9;

/// One parsed XML file, kept alive while its nodes are in use, with line lookup for messages.
struct XmlFile {
  fs::path path;
  std::string text;
  pugi::xml_document doc;
  std::vector<std::size_t> line_starts;

  [[nodiscard]] int lineOfOffset(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it =
        std::upper_bound(line_starts.begin(), line_starts.end(), static_cast<std::size_t>(offset));
    return static_cast<int>(it - line_starts.begin());
  }
  /// "file:line" of a node (just "file" if pugixml cannot tell).
  [[nodiscard]] std::string where(const pugi::xml_node& node) const {
    const int line = lineOfOffset(node.offset_debug());
    return line > 0 ? path.string() + ":" + std::to_string(line) : path.string();
  }
};

std::unique_ptr<XmlFile> parseXmlFile(const fs::path& path, const std::string& what) {
  auto file = std::make_unique<XmlFile>();
  file->path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "cannot open " + what);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  file->text = buffer.str();
  file->line_starts.push_back(0);
  for (std::size_t i = 0; i < file->text.size(); ++i) {
    if (file->text[i] == '\n') file->line_starts.push_back(i + 1);
  }
  // pugixml (unlike tinyxml2) accepts the comment that precedes <?xml ...?> in cafe.world.
  const pugi::xml_parse_result r = file->doc.load_buffer(file->text.data(), file->text.size());
  if (!r) {
    const int line = file->lineOfOffset(r.offset);
    const std::size_t col = static_cast<std::size_t>(r.offset) -
                            file->line_starts[static_cast<std::size_t>(line - 1)] + 1;
    throw ConfigError(path.string() + ":" + std::to_string(line),
                      what + " is not well-formed XML: " + r.description() + " (line " +
                          std::to_string(line) + ", column " + std::to_string(col) +
                          ", byte offset " + std::to_string(r.offset) + ")");
  }
  return file;
}

std::string show(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Whitespace-separated numbers of an element's text; throws naming the element on bad text.
std::vector<double> parseNumbers(const XmlFile& file, const pugi::xml_node& node) {
  std::vector<double> out;
  const std::string text = node.text().as_string();
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    const char* tok = p;
    while (p < end && !std::isspace(static_cast<unsigned char>(*p))) ++p;
    double v = 0.0;
    // from_chars does not accept a leading '+'.
    const char* first = (*tok == '+') ? tok + 1 : tok;
    const auto [ptr, ec] = std::from_chars(first, p, v);
    if (ec != std::errc() || ptr != p || !std::isfinite(v)) {
      throw ConfigError(file.where(node), "<" + std::string(node.name()) +
                                              ">: expected finite numbers, got \"" + trim(text) +
                                              "\"");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> parseFixed(const XmlFile& file, const pugi::xml_node& node, std::size_t n) {
  std::vector<double> v = parseNumbers(file, node);
  if (v.size() != n) {
    throw ConfigError(file.where(node), "<" + std::string(node.name()) + ">: expected " +
                                            std::to_string(n) + " numbers, got \"" +
                                            trim(node.text().as_string()) + "\"");
  }
  return v;
}

Vec3 parseVec3(const XmlFile& file, const pugi::xml_node& node) {
  const auto v = parseFixed(file, node, 3);
  return {v[0], v[1], v[2]};
}

double parseScalar(const XmlFile& file, const pugi::xml_node& node) {
  return parseFixed(file, node, 1)[0];
}

bool parseBool(const XmlFile& file, const pugi::xml_node& node) {
  const std::string t = trim(node.text().as_string());
  if (t == "1" || t == "true") return true;
  if (t == "0" || t == "false") return false;
  throw ConfigError(file.where(node), "<" + std::string(node.name()) +
                                          ">: expected 0, 1, true or false, got \"" + t + "\"");
}

/// The <pose> child of `parent` as a transform (identity if absent or empty). SDF poses are
/// "x y z roll pitch yaw", R = Rz(yaw) Ry(pitch) Rx(roll).
Isometry3 parsePose(const XmlFile& file, const pugi::xml_node& parent) {
  const pugi::xml_node pose = parent.child("pose");
  if (!pose || trim(pose.text().as_string()).empty()) return Isometry3::Identity();
  const auto v = parseFixed(file, pose, 6);
  return makeIsometry(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
}

bool matchesAny(const std::string& name, const std::vector<std::string>& patterns) {
  for (const std::string& p : patterns) {
    if (!p.empty() && p.back() == '*') {
      if (name.compare(0, p.size() - 1, p, 0, p.size() - 1) == 0) return true;
    } else if (name == p) {
      return true;
    }
  }
  return false;
}

/// "person1_0.5_0.5_1.8" -> (0.5, 0.5, 1.8): uav_simulator encodes the person size in the name.
std::optional<Vec3> sizeFromName(const std::string& name) {
  Vec3 size;
  std::size_t end = name.size();
  for (int k = 2; k >= 0; --k) {
    const std::size_t us = name.rfind('_', end == 0 ? 0 : end - 1);
    if (us == std::string::npos || us + 1 >= end) return std::nullopt;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(name.data() + us + 1, name.data() + end, v);
    if (ec != std::errc() || ptr != name.data() + end || !(v > 0.0) || !std::isfinite(v)) {
      return std::nullopt;
    }
    size[k] = v;
    end = us;
  }
  return size;
}

struct StateEntry {
  Isometry3 pose = Isometry3::Identity();
  bool has_pose = false;
  std::optional<Vec3> scale;
  std::string where;
};

std::pair<int, int> parseVersion(const std::string& s) {
  int major = 0, minor = 0;
  const auto dot = s.find('.');
  std::from_chars(s.data(), s.data() + (dot == std::string::npos ? s.size() : dot), major);
  if (dot != std::string::npos) std::from_chars(s.data() + dot + 1, s.data() + s.size(), minor);
  return {major, minor};
}

class WorldLoader {
 public:
  WorldLoader(const fs::path& world_file, const GazeboLoadOptions& options)
      : world_file_(world_file), options_(options) {}

  GazeboWorld run() {
    const XmlFile& file = keep(parseXmlFile(world_file_, "world file"));
    pugi::xml_node world = file.doc.child("sdf").child("world");
    if (!world) world = file.doc.child("world");
    if (!world) {
      const pugi::xml_node root = file.doc.document_element();
      throw ConfigError(file.path.string(),
                        "no <world> element (expected <sdf><world>...</world></sdf>, found <" +
                            std::string(root ? root.name() : "") + ">)");
    }
    if (world.next_sibling("world")) {
      warn(file.where(world.next_sibling("world")) + ": only the first <world> is loaded");
    }
    // <state> may follow the models it describes, so read it first.
    for (const pugi::xml_node state : world.children("state")) readState(file, state);

    for (const pugi::xml_node child : world.children()) {
      const std::string tag = child.name();
      if (tag == "model") {
        loadModel(file, child, Isometry3::Identity(), "", std::nullopt, "", true, 0);
      } else if (tag == "include") {
        loadInclude(file, child, Isometry3::Identity(), "", true, 0);
      } else if (tag == "actor") {
        addActor(file, child);
      }
    }
    for (const auto& [name, entry] : state_) {
      if (!used_state_.contains(name) && !matchesAny(name, options_.excluded_models)) {
        warn(entry.where + ": <state> names model '" + name +
             "', which the world does not define; ignored");
      }
    }
    return std::move(out_);
  }

 private:
  const XmlFile& keep(std::unique_ptr<XmlFile> f) {
    files_.push_back(std::move(f));
    return *files_.back();
  }

  void warn(const std::string& message) { out_.warnings.push_back(message); }

  /// A missing resource: a warning, or an error in strict mode.
  void missing(const std::string& message) {
    if (options_.strict) throw ConfigError(message + " (strict mode)");
    warn(message);
  }

  void readState(const XmlFile& file, const pugi::xml_node& state) {
    for (const pugi::xml_node m : state.children("model")) {
      StateEntry e;
      e.where = file.where(m);
      if (const pugi::xml_node p = m.child("pose")) {
        e.pose = parsePose(file, m);
        e.has_pose = !trim(p.text().as_string()).empty();
      }
      if (const pugi::xml_node s = m.child("scale")) e.scale = parseVec3(file, s);
      state_[m.attribute("name").as_string()] = e;
    }
  }

  void addActor(const XmlFile& file, const pugi::xml_node& actor) {
    GazeboPerson p;
    p.name = actor.attribute("name").as_string();
    p.position_m = parsePose(file, actor).translation();
    p.walker.name = p.name;
    p.walker.waypoints_m = {p.position_m};
    if (actor.child("script").child("trajectory")) {
      warn(file.where(actor) + ": actor '" + p.name +
           "': <script> trajectories are not read; the person stands at its pose");
    }
    out_.people.push_back(std::move(p));
  }

  static pugi::xml_node obstaclePlugin(const pugi::xml_node& node) {
    for (const pugi::xml_node plugin : node.children("plugin")) {
      if (std::string(plugin.attribute("filename").as_string()).find("obstaclePathPlugin") !=
          std::string::npos) {
        return plugin;
      }
    }
    return {};
  }

  /// Reads uav_simulator's obstaclePathPlugin parameters (defaults as in its source: loop false,
  /// velocity 1.0 m/s, angular_velocity 0.8 rad/s, orientation true).
  void readObstaclePath(const XmlFile& file, const pugi::xml_node& plugin, GazeboPerson* p) {
    WalkerSpec& w = p->walker;
    const std::string who = file.where(plugin) + ": model '" + p->name + "' obstaclePathPlugin";
    bool loop = false, orientation = true;
    double velocity = 1.0, angular_velocity = 0.8;
    if (const auto n = plugin.child("loop")) loop = parseBool(file, n);
    if (const auto n = plugin.child("orientation")) orientation = parseBool(file, n);
    if (const auto n = plugin.child("velocity")) velocity = parseScalar(file, n);
    if (const auto n = plugin.child("angular_velocity")) angular_velocity = parseScalar(file, n);
    if (!(velocity > 0.0)) {
      throw ConfigError(who, "<velocity> must be > 0, got " + show(velocity));
    }
    if (!(angular_velocity > 0.0)) {
      throw ConfigError(who, "<angular_velocity> must be > 0, got " + show(angular_velocity));
    }
    std::vector<Vec3> waypoints;
    for (const pugi::xml_node wp : plugin.child("path").children("waypoint")) {
      waypoints.push_back(parseVec3(file, wp));  // world frame, as the plugin uses them
    }
    bool distinct = false;
    for (std::size_t i = 1; i < waypoints.size(); ++i) {
      distinct = distinct || (waypoints[i] - waypoints[0]).norm() > kNumberTolerance;
    }
    if (!distinct) {
      warn(who + ": fewer than 2 distinct <path> waypoints; the person stands still");
      return;
    }
    p->has_path = true;
    w.waypoints_m = std::move(waypoints);
    // loop=0 mirrors the path (p0..pn..p0), loop=1 closes it (p0..pn,p0).
    w.mode = loop ? WalkerPathMode::kLoop : WalkerPathMode::kBackAndForth;
    w.speed_mps = velocity;
    // Without <orientation> the plugin never rotates the person: no turning time at all.
    w.turn_rate_radps = orientation ? angular_velocity : 0.0;
    w.behaviour = WalkerBehaviour::kIgnore;
  }

  void addPerson(const XmlFile& file, const pugi::xml_node& model, const pugi::xml_node& include,
                 const std::string& name, const Isometry3& T_world_model) {
    GazeboPerson p;
    p.name = name;
    p.position_m = T_world_model.translation();
    p.walker.name = name;
    if (const auto size = sizeFromName(name)) p.walker.size_m = *size;
    p.walker.waypoints_m = {p.position_m};
    pugi::xml_node plugin = include ? obstaclePlugin(include) : pugi::xml_node();
    if (!plugin) plugin = obstaclePlugin(model);
    if (plugin) readObstaclePath(file, plugin, &p);
    out_.people.push_back(std::move(p));
  }

  /// Loads one <model> element. `pose_override`/`name_override` come from an <include>.
  void loadModel(const XmlFile& file, const pugi::xml_node& model, const Isometry3& T_world_parent,
                 const std::string& scope, const std::optional<Isometry3>& pose_override,
                 const std::string& name_override, bool top_level, int depth,
                 const pugi::xml_node& include = {}) {
    const std::string local =
        name_override.empty() ? std::string(model.attribute("name").as_string()) : name_override;
    const std::string name = scope.empty() ? local : scope + "::" + local;
    if (top_level && matchesAny(local, options_.excluded_models)) return;

    Isometry3 T_parent_model = pose_override ? *pose_override : parsePose(file, model);
    bool from_state = false;
    if (top_level) {
      if (const auto it = state_.find(local); it != state_.end()) {
        used_state_.insert(local);
        // Gazebo applies a saved <state> over the model's <pose>: the corridor world's walls sit
        // 11 m away from their <pose> without it.
        if (it->second.has_pose) {
          T_parent_model = it->second.pose;
          from_state = true;
        }
        if (it->second.scale && (*it->second.scale - Vec3::Ones()).norm() > kNumberTolerance) {
          // Gazebo saves a scaled model with its geometry already scaled: applying the state
          // scale again would scale it twice.
          warn(it->second.where + ": <state> scale of model '" + local +
               "' is not applied (the saved geometry already carries it)");
        }
      }
    }
    const Isometry3 T_world_model = T_world_parent * T_parent_model;

    const bool person = matchesAny(local, options_.person_models) ||
                        !obstaclePlugin(model).empty() ||
                        (include && !obstaclePlugin(include).empty());
    if (person) {
      addPerson(file, model, include, name, T_world_model);
      return;
    }

    const std::size_t record = out_.models.size();
    out_.models.push_back({name, out_.static_mesh.triangleCount(), 0, Aabb(), from_state});
    for (const pugi::xml_node link : model.children("link")) {
      const Isometry3 T_world_link = T_world_model * parsePose(file, link);
      for (const pugi::xml_node visual : link.children("visual")) {
        loadVisual(file, visual, T_world_link * parsePose(file, visual), name);
      }
    }
    GazeboModelInfo& info = out_.models[record];
    info.triangle_count = out_.static_mesh.triangleCount() - info.first_triangle;
    info.bounds = out_.static_mesh.bounds(info.first_triangle, info.triangle_count);

    for (const pugi::xml_node child : model.children()) {
      const std::string tag = child.name();
      if (tag == "model") {
        loadModel(file, child, T_world_model, name, std::nullopt, "", false, depth);
      } else if (tag == "include") {
        loadInclude(file, child, T_world_model, name, false, depth);
      }
    }
  }

  void loadInclude(const XmlFile& file, const pugi::xml_node& inc, const Isometry3& T_world_parent,
                   const std::string& scope, bool top_level, int depth) {
    const std::string uri = trim(inc.child("uri").text().as_string());
    if (uri.empty()) throw ConfigError(file.where(inc), "<include> without <uri>");
    if (depth >= kMaxIncludeDepth) {
      throw ConfigError(file.where(inc), "<include> of '" + uri + "' nested more than " +
                                             std::to_string(kMaxIncludeDepth) +
                                             " levels deep (an include cycle?)");
    }
    const std::string name_override = trim(inc.child("name").text().as_string());
    if (top_level && !name_override.empty() &&
        matchesAny(name_override, options_.excluded_models)) {
      return;
    }
    const std::optional<fs::path> dir = resolveModelDir(uri, file.path.parent_path());
    if (!dir) {
      missing(file.where(inc) + ": <include> '" + uri + "': model not found in the model paths" +
              modelPathList() + " of world " + world_file_.string());
      return;
    }
    const std::optional<fs::path> sdf = modelSdfFile(*dir, file, inc);
    if (!sdf) return;
    const XmlFile& mfile = keep(parseXmlFile(*sdf, "model file"));
    const pugi::xml_node model = mfile.doc.child("sdf").child("model");
    if (!model) {
      throw ConfigError(mfile.path.string(),
                        "no <sdf><model> element (included by " + file.where(inc) + ")");
    }
    std::optional<Isometry3> pose_override;
    if (inc.child("pose")) pose_override = parsePose(file, inc);
    loadModel(mfile, model, T_world_parent, scope, pose_override, name_override, top_level,
              depth + 1, inc);
  }

  /// "; world <file>" when `file` is not the world file itself (an included model).
  std::string inWorld(const XmlFile& file) const {
    return file.path == world_file_ ? "" : "; world " + world_file_.string();
  }

  std::string modelPathList() const {
    std::string s = " [";
    for (std::size_t i = 0; i < options_.model_paths.size(); ++i) {
      s += (i ? ", " : "") + options_.model_paths[i].string();
    }
    return s + "]";
  }

  /// model://NAME -> the first model path holding NAME/; file:// and plain paths -> a folder.
  std::optional<fs::path> resolveModelDir(const std::string& uri, const fs::path& base) const {
    std::error_code ec;
    if (uri.rfind("model://", 0) == 0) {
      std::string name = uri.substr(8);
      while (!name.empty() && name.back() == '/') name.pop_back();
      for (const fs::path& p : options_.model_paths) {
        if (fs::is_directory(p / name, ec)) return p / name;
      }
      return std::nullopt;
    }
    for (const fs::path& candidate : fileCandidates(uri, base)) {
      if (fs::is_directory(candidate, ec)) return candidate;
    }
    return std::nullopt;
  }

  /// Where a file:// or plain URI may point: absolute as is; relative against the including
  /// file's folder, the world's folder and the model paths' parents (Gazebo's file:// rule).
  std::vector<fs::path> fileCandidates(const std::string& uri, const fs::path& base) const {
    std::string rest = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
    const fs::path p(rest);
    if (p.is_absolute()) return {p};
    std::vector<fs::path> out = {base / p, world_file_.parent_path() / p};
    for (const fs::path& mp : options_.model_paths) out.push_back(mp.parent_path() / p);
    return out;
  }

  /// The SDF file of a model folder: model.config's highest <sdf version> <= 1.7, else model.sdf.
  std::optional<fs::path> modelSdfFile(const fs::path& dir, const XmlFile& from,
                                       const pugi::xml_node& inc) {
    std::error_code ec;
    const fs::path config = dir / "model.config";
    if (fs::is_regular_file(config, ec)) {
      const XmlFile& cfg = keep(parseXmlFile(config, "model.config"));
      std::optional<std::pair<int, int>> best;
      std::string best_file;
      for (const pugi::xml_node sdf : cfg.doc.child("model").children("sdf")) {
        const auto v = parseVersion(sdf.attribute("version").as_string());
        if (v > std::pair<int, int>{1, 7}) continue;
        if (!best || v > *best) {
          best = v;
          best_file = trim(sdf.text().as_string());
        }
      }
      if (best && !best_file.empty()) {
        if (fs::is_regular_file(dir / best_file, ec)) return dir / best_file;
        missing(from.where(inc) + ": model " + dir.string() + ": " + best_file +
                " (named by model.config) not found; world " + world_file_.string());
        return std::nullopt;
      }
    }
    if (fs::is_regular_file(dir / "model.sdf", ec)) return dir / "model.sdf";
    missing(from.where(inc) + ": model " + dir.string() +
            " has no model.config with an <sdf version> <= 1.7 and no model.sdf; world " +
            world_file_.string());
    return std::nullopt;
  }

  std::optional<fs::path> resolveMeshFile(const std::string& uri, const fs::path& base) const {
    std::error_code ec;
    if (uri.rfind("model://", 0) == 0) {
      const std::string rest = uri.substr(8);
      for (const fs::path& p : options_.model_paths) {
        if (fs::is_regular_file(p / rest, ec)) return p / rest;
      }
      return std::nullopt;
    }
    for (const fs::path& candidate : fileCandidates(uri, base)) {
      if (fs::is_regular_file(candidate, ec)) return candidate;
    }
    return std::nullopt;
  }

  const TriangleMesh& meshFor(const fs::path& path, const std::string& where) {
    const std::string key = fs::absolute(path).lexically_normal().string();
    if (const auto it = mesh_cache_.find(key); it != mesh_cache_.end()) return it->second;
    try {
      return mesh_cache_.emplace(key, loadMeshFile(path)).first->second;
    } catch (const ConfigError& e) {
      throw ConfigError(where, e.what());
    }
  }

  void loadVisual(const XmlFile& file, const pugi::xml_node& visual, const Isometry3& T_world_vis,
                  const std::string& model_name) {
    const pugi::xml_node geometry = visual.child("geometry");
    if (!geometry) return;
    const std::string where = file.where(visual) + ": model '" + model_name + "' visual '" +
                              visual.attribute("name").as_string() + "'";
    for (const pugi::xml_node g : geometry.children()) {
      if (g.type() != pugi::node_element) continue;
      const std::string kind = g.name();
      if (kind == "box") {
        const Vec3 size = g.child("size") ? parseVec3(file, g.child("size")) : Vec3::Ones();
        if (size.minCoeff() < 0.0) throw ConfigError(file.where(g), "<box><size> must be >= 0");
        if (size.minCoeff() > 0.0) out_.static_mesh.append(makeBoxMesh(size), T_world_vis);
      } else if (kind == "cylinder") {
        const double r = g.child("radius") ? parseScalar(file, g.child("radius")) : 0.5;
        const double l = g.child("length") ? parseScalar(file, g.child("length")) : 1.0;
        if (r < 0.0 || l < 0.0) throw ConfigError(file.where(g), "<cylinder> sizes must be >= 0");
        if (r > 0.0 && l > 0.0) out_.static_mesh.append(makeCylinderMesh(r, l), T_world_vis);
      } else if (kind == "sphere") {
        const double r = g.child("radius") ? parseScalar(file, g.child("radius")) : 0.5;
        if (r < 0.0) throw ConfigError(file.where(g), "<sphere><radius> must be >= 0");
        if (r > 0.0) out_.static_mesh.append(makeSphereMesh(r), T_world_vis);
      } else if (kind == "plane") {
        const Vec3 normal = g.child("normal") ? parseVec3(file, g.child("normal")) : Vec3::UnitZ();
        std::vector<double> size = {1.0, 1.0};
        if (g.child("size")) size = parseFixed(file, g.child("size"), 2);
        if (size[0] < 0.0 || size[1] < 0.0) {
          throw ConfigError(file.where(g), "<plane><size> must be >= 0");
        }
        if (size[0] > 0.0 && size[1] > 0.0) {
          out_.static_mesh.append(makePlaneMesh(normal, size[0], size[1]), T_world_vis);
        }
      } else if (kind == "mesh") {
        const std::string uri = trim(g.child("uri").text().as_string());
        if (uri.empty()) throw ConfigError(file.where(g), "<mesh> without <uri>");
        const Vec3 scale = g.child("scale") ? parseVec3(file, g.child("scale")) : Vec3::Ones();
        if (g.child("submesh")) {
          warn(where + ": <submesh> is not supported; the whole mesh is used");
        }
        // A zero scale component makes the visual degenerate: Gazebo shows nothing.
        if (scale.cwiseAbs().minCoeff() <= 0.0) continue;
        const std::optional<fs::path> path = resolveMeshFile(uri, file.path.parent_path());
        if (!path) {
          missing(where + ": mesh file " + uri + " not found (model paths" + modelPathList() + ")" +
                  inWorld(file));
          continue;
        }
        out_.static_mesh.append(meshFor(*path, where), T_world_vis, scale);
      } else if (kind == "empty") {
        continue;
      } else {
        warn(where + ": geometry <" + kind + "> is not supported; ignored");
      }
    }
  }

  fs::path world_file_;
  const GazeboLoadOptions& options_;
  GazeboWorld out_;
  std::vector<std::unique_ptr<XmlFile>> files_;
  std::map<std::string, StateEntry> state_;
  std::set<std::string> used_state_;
  std::map<std::string, TriangleMesh> mesh_cache_;
};

}  // namespace

GazeboWorld loadGazeboWorld(const fs::path& world_file, const GazeboLoadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(world_file, ec)) {
    throw ConfigError(world_file.string(), "world file not found");
  }
  return WorldLoader(world_file, options).run();
}

}  // namespace dep
