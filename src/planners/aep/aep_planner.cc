#include "dep/planners/aep/aep_planner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "../param_fields.h"
#include "../receding_horizon.h"
#include "dep/core/config_error.h"
#include "dep/map/occupancy_map.h"
#include "dep/planners/motion_checks.h"
#include "dep/planning/free_space_search.h"

namespace dep {
namespace {

void visit(AepParams& p, const detail::ParamFields& f) {
  f.real("max_sampling_radius_m", p.max_sampling_radius_m);
  f.real("extension_range_m", p.extension_range_m);
  f.integer("initial_iterations", p.initial_iterations);
  f.integer("cutoff_iterations", p.cutoff_iterations);
  f.real("lambda", p.lambda);
  f.real("gain_range_m", p.gain_range_m);
  f.real("zero_gain", p.zero_gain);
  f.real("frontier_gain", p.frontier_gain);
  f.real("sigma_threshold", p.sigma_threshold);
  f.real("gp_length_m", p.gp_length_m);
  f.real("gp_sigma_f", p.gp_sigma_f);
  f.real("gp_sigma_n", p.gp_sigma_n);
  f.real("gp_box_half_m", p.gp_box_half_m);
  f.real("reevaluate_period_s", p.reevaluate_period_s);
  f.real("reevaluate_min_gain", p.reevaluate_min_gain);
  f.integer("yaw_bins", p.yaw_bins);
  f.integer("max_global_candidates", p.max_global_candidates);
  detail::visitMotionAndThreat(f, p.motion, p.threat);
}

// Attempts to draw one valid local sample before the growth gives up for this plan.
constexpr int kMaxDrawsPerNode = 2000;

}  // namespace

void AepParams::validate(const std::string& prefix) const {
  const std::string f = prefix + ".";
  requireInRange(max_sampling_radius_m, 0.1, 1000.0, f + "max_sampling_radius_m");
  requireInRange(extension_range_m, 0.05, 20.0, f + "extension_range_m");
  detail::requireIntInRange(initial_iterations, 1, 100000, f + "initial_iterations");
  detail::requireIntInRange(cutoff_iterations, 1, 1000000, f + "cutoff_iterations");
  if (cutoff_iterations < initial_iterations) {
    throw ConfigError(f + "cutoff_iterations", "must be at least initial_iterations (" +
                                                   std::to_string(initial_iterations) + ")");
  }
  requireInRange(lambda, 0.0, 100.0, f + "lambda");
  requireInRange(gain_range_m, 0.05, 20.0, f + "gain_range_m");
  requireFinite(zero_gain, f + "zero_gain");
  requireFinite(frontier_gain, f + "frontier_gain");
  requireNonNegative(sigma_threshold, f + "sigma_threshold");
  requirePositive(gp_length_m, f + "gp_length_m");
  requirePositive(gp_sigma_f, f + "gp_sigma_f");
  requirePositive(gp_sigma_n, f + "gp_sigma_n");
  requireInRange(gp_box_half_m, 0.0, 100.0, f + "gp_box_half_m");
  requireInRange(reevaluate_period_s, 0.0, 1e6, f + "reevaluate_period_s");
  requireFinite(reevaluate_min_gain, f + "reevaluate_min_gain");
  detail::requireIntInRange(yaw_bins, 1, 360, f + "yaw_bins");
  detail::requireIntInRange(max_global_candidates, 1, 1000, f + "max_global_candidates");
  motion.validate(f + "motion");
  threat.validate(f + "threat");
}

AepParams AepParams::fromParams(const ParamSet& params) {
  return detail::readParams<AepParams>(params, "aep", visit);
}

ParamSet AepParams::toParams() const { return detail::writeParams(*this, visit); }

AepPlanner::AepPlanner(const AepParams& params) : params_(params) { params_.validate("aep"); }

void AepPlanner::setup(const PlanningContext& context) {
  if (context.map == nullptr || context.collision == nullptr || context.rng == nullptr) {
    throw std::invalid_argument("AepPlanner::setup: the context needs a map, a checker, an rng");
  }
  clear();
  context_ = context;
  gain_ = unknownVolumeGain(context, params_.gain_range_m, params_.yaw_bins);
  tight_ = bareBoxChecker(context);
  ready_ = true;
}

void AepPlanner::clear() {
  ready_ = false;
  gain_.reset();
  tight_.reset();
  cache_.clear();
  cache_index_.clear();
  last_reevaluation_s_ = -1e9;
  tree_.clear();
  kept_branch_.clear();
  last_path_.clear();
  gp_predictions_ = 0;
  casts_ = 0;
}

PlannerSpecs AepPlanner::specs() const {
  PlannerSpecs s;
  s.handles_dynamic_obstacles = true;
  s.incremental = true;  // the gain cache
  return s;
}

void AepPlanner::plannerData(PlannerData& data) const {
  data = {};
  for (std::size_t i = 0; i < tree_.size(); ++i) {
    data.nodes.push_back({tree_[i].pose.position_m, tree_[i].score});
    if (tree_[i].parent >= 0) data.edges.emplace_back(static_cast<std::size_t>(tree_[i].parent), i);
  }
  for (const Cached& c : cache_) {
    if (c.gain > params_.frontier_gain) {
      data.candidates.push_back(data.nodes.size());
      data.nodes.push_back({c.position_m, c.gain});
    }
  }
  data.last_path = last_path_;
}

void AepPlanner::castGain(const Vec3& p, double* gain, double* yaw) const {
  // The best hfov-wide sector: each bin's pinhole count is the frustum at that heading.
  const NodeGain g = gain_->evaluate(p);
  int best = 0;
  for (int b = 1; b < static_cast<int>(g.yaw_gains.size()); ++b) {
    if (g.yaw_gains[static_cast<std::size_t>(b)] > g.yaw_gains[static_cast<std::size_t>(best)]) {
      best = b;
    }
  }
  *gain = (g.yaw_gains.empty() ? 0.0 : g.yaw_gains[static_cast<std::size_t>(best)]) *
          std::pow(context_.map->resolution(), 3);
  *yaw = wrapAngle(gain_->binYaw_rad(best));
}

void AepPlanner::addToCache(const Vec3& p, double gain, double yaw) {
  const auto near = cache_index_.nearest(p);
  if (near && near->distance_m < 0.01) {
    cache_[static_cast<std::size_t>(near->id)] = {
        cache_[static_cast<std::size_t>(near->id)].position_m, gain, yaw};
    return;
  }
  cache_index_.add(static_cast<PointId>(cache_.size()), p);
  cache_.push_back({p, gain, yaw});
}

void AepPlanner::nodeGain(const Vec3& p, double* gain, double* yaw, bool* cast) {
  // The GP over the cached nodes in a box around p (zero mean, squared exponential).
  const double h = params_.gp_box_half_m;
  std::vector<int> train;
  for (const Neighbor& n : cache_index_.radius(p, h * std::sqrt(3.0))) {
    const Vec3 d = cache_[static_cast<std::size_t>(n.id)].position_m - p;
    if (d.cwiseAbs().maxCoeff() <= h) train.push_back(static_cast<int>(n.id));
  }
  if (!train.empty()) {
    const auto m = static_cast<Eigen::Index>(train.size());
    const double l2 = 2.0 * params_.gp_length_m * params_.gp_length_m;
    const double sf2 = params_.gp_sigma_f * params_.gp_sigma_f;
    auto kernel = [&](const Vec3& a, const Vec3& b) {
      return sf2 * std::exp(-(a - b).squaredNorm() / l2);
    };
    Eigen::MatrixXd k(m, m);
    Eigen::VectorXd y(m);
    Eigen::VectorXd ks(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Cached& ci = cache_[static_cast<std::size_t>(train[static_cast<std::size_t>(i)])];
      y(i) = ci.gain;
      ks(i) = kernel(ci.position_m, p);
      for (Eigen::Index j = 0; j <= i; ++j) {
        const Cached& cj = cache_[static_cast<std::size_t>(train[static_cast<std::size_t>(j)])];
        k(i, j) = k(j, i) = kernel(ci.position_m, cj.position_m);
      }
      k(i, i) += params_.gp_sigma_n * params_.gp_sigma_n;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(k);
    if (llt.info() == Eigen::Success) {
      const Eigen::VectorXd alpha = llt.solve(y);
      const Eigen::VectorXd v = llt.matrixL().solve(ks);
      const double variance = sf2 - v.squaredNorm();
      if (variance < params_.sigma_threshold) {
        *gain = ks.dot(alpha);
        // The nearest cached node's yaw.
        int nearest = train.front();
        for (int id : train) {
          if ((cache_[static_cast<std::size_t>(id)].position_m - p).squaredNorm() <
              (cache_[static_cast<std::size_t>(nearest)].position_m - p).squaredNorm()) {
            nearest = id;
          }
        }
        *yaw = cache_[static_cast<std::size_t>(nearest)].yaw_rad;
        *cast = false;
        ++gp_predictions_;
        return;
      }
    }
  }
  castGain(p, gain, yaw);
  *cast = true;
  ++casts_;
  addToCache(p, *gain, *yaw);
}

PlanningResult AepPlanner::plan(const PlanningRequest& request, const TerminationCondition& stop) {
  PlanningResult result;
  if (!ready_) {
    result.status = PlanningStatus::kInvalidStart;
    result.message = "aep: setup() was not called";
    return result;
  }
  const Pose root = request.current;
  // Cached nodes near the robot are cast again now and then, so seen frontiers stop being ones.
  if (request.time_s - last_reevaluation_s_ >= params_.reevaluate_period_s) {
    last_reevaluation_s_ = request.time_s;
    const double reach = 2.0 * params_.gain_range_m;
    for (Cached& c : cache_) {
      if ((c.position_m - root.position_m).cwiseAbs().maxCoeff() <= reach &&
          c.gain > params_.reevaluate_min_gain) {
        castGain(c.position_m, &c.gain, &c.yaw_rad);
      }
    }
  }

  std::vector<Node> tree;
  KdTreeNeighbors nn;
  Node r;
  r.pose = root;
  bool cast = false;
  double yaw = 0.0;
  nodeGain(root.position_m, &r.gain, &yaw, &cast);
  r.score = r.gain;
  tree.push_back(r);
  nn.add(0, root.position_m);
  int best = -1;
  auto addNode = [&](const Vec3& p, int parent) {
    Node n;
    double node_yaw = 0.0;
    nodeGain(p, &n.gain, &node_yaw, &cast);
    n.pose = {p, node_yaw};
    n.parent = parent;
    const Node& par = tree[static_cast<std::size_t>(parent)];
    const double edge = (p - par.pose.position_m).norm();
    n.cost_m = par.cost_m + edge;
    n.score = par.score + n.gain * std::exp(-params_.lambda * edge);
    const int id = static_cast<int>(tree.size());
    tree.push_back(n);
    nn.add(static_cast<PointId>(id), p);
    if (best < 0 || n.score > tree[static_cast<std::size_t>(best)].score) best = id;
  };
  // The kept branch, as a chain from the root, gains cast again.
  int chain = 0;
  for (const Pose& p : kept_branch_) {
    const Vec3& from = tree[static_cast<std::size_t>(chain)].pose.position_m;
    if (chain == 0 ? !startSegmentFree(*context_.collision, from, p.position_m,
                                       startTrust_m(*context_.collision))
                   : !context_.collision->segmentFree(from, p.position_m)) {
      break;
    }
    addNode(p.position_m, chain);
    chain = static_cast<int>(tree.size()) - 1;
  }

  Rng& rng = *context_.rng;
  const OccupancyMap& map = *context_.map;
  const Aabb& bounds = context_.bounds;
  for (int n = 0; n < params_.initial_iterations ||
                  (n < params_.cutoff_iterations &&
                   (best < 0 || tree[static_cast<std::size_t>(best)].score < params_.zero_gain));
       ++n) {
    if (stop()) {
      tree_ = std::move(tree);
      result.status = PlanningStatus::kTimeout;
      result.message = "aep: stopped while growing the tree";
      return result;
    }
    bool added = false;
    for (int draw = 0; draw < kMaxDrawsPerNode && !added; ++draw) {
      Vec3 s;
      do {
        s = Vec3(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
      } while (s.squaredNorm() > 1.0);
      s = root.position_m + params_.max_sampling_radius_m * s;
      if (!bounds.contains(s)) continue;
      // Parent: the cheapest node near the sample, else the nearest.
      int parent = -1;
      for (const Neighbor& q : nn.radius(s, params_.extension_range_m + 0.5)) {
        if (parent < 0 || tree[static_cast<std::size_t>(q.id)].cost_m <
                              tree[static_cast<std::size_t>(parent)].cost_m) {
          parent = static_cast<int>(q.id);
        }
      }
      if (parent < 0) parent = static_cast<int>(nn.nearest(s)->id);
      const Vec3 from = tree[static_cast<std::size_t>(parent)].pose.position_m;
      Vec3 d = s - from;
      if (d.norm() < 1e-6) continue;
      if (d.norm() > params_.extension_range_m) d *= params_.extension_range_m / d.norm();
      const Vec3 p = from + d;
      if (!bounds.contains(p) || map.state(p) == VoxelState::kUnknown) continue;
      // From the robot itself, the shared start rule (the camera never sees straight above or
      // below it).
      if (parent == 0
              ? !startSegmentFree(*context_.collision, from, p, startTrust_m(*context_.collision))
              : !context_.collision->segmentFree(from, p)) {
        continue;
      }
      addNode(p, parent);
      added = true;
    }
    if (!added) break;
  }
  result.stats.emplace_back("tree_nodes", static_cast<double>(tree.size()));
  result.stats.emplace_back("cache_nodes", static_cast<double>(cache_.size()));
  result.stats.emplace_back("gp_predictions", static_cast<double>(gp_predictions_));
  result.stats.emplace_back("gain_casts", static_cast<double>(casts_));

  if (best >= 0 && tree[static_cast<std::size_t>(best)].score > params_.zero_gain) {
    // Local stage: the first edge of the best branch whose flight is safe.
    const auto edge =
        detail::bestSafeFirstEdge(tree, params_.zero_gain, root, [&](const std::vector<Pose>& p) {
          return safeFlownProfile(context_, *tight_, params_.motion, params_.threat, request, p);
        });
    if (edge) {
      kept_branch_ = edge->kept;
      result.status = PlanningStatus::kTrajectory;
      result.trajectory.waypoints = edge->poses;
      result.trajectory.expected_time_s = edge->profile.duration_s();
      result.trajectory.score = tree[static_cast<std::size_t>(edge->goal)].score;
      result.stats.emplace_back("stage_local", 1.0);
      last_path_ = edge->poses;
      tree_ = std::move(tree);
      return result;
    }
    tree_ = std::move(tree);
    kept_branch_.clear();
    result.status = PlanningStatus::kNoSafePath;
    result.message = "aep: every first edge with gain is threatened or leaves free space";
    return result;
  }
  tree_ = std::move(tree);
  kept_branch_.clear();
  PlanningResult global = frontierStage(request, stop);
  global.stats.insert(global.stats.begin(), result.stats.begin(), result.stats.end());
  global.stats.emplace_back("stage_local", 0.0);
  return global;
}

PlanningResult AepPlanner::frontierStage(const PlanningRequest& request,
                                         const TerminationCondition& stop) {
  PlanningResult result;
  const Vec3 here = request.current.position_m;
  std::vector<int> frontiers;
  for (int i = 0; i < static_cast<int>(cache_.size()); ++i) {
    if (cache_[static_cast<std::size_t>(i)].gain > params_.frontier_gain) {
      frontiers.push_back(i);
    }
  }
  if (frontiers.empty()) {
    result.status = request.replan ? PlanningStatus::kNoSafePath : PlanningStatus::kComplete;
    result.message = "aep: no cached node with gain left";
    return result;
  }
  const CollisionChecker& checker = *context_.collision;
  const VoxelLattice& lattice = context_.map->lattice();
  // One search over the free space; a frontier's path length is that of its own voxel (or the
  // best neighbour of it) plus the last step onto the node. The search stops once it has settled
  // every such voxel where the box fits (the others it never settles): Dijkstra's distances and
  // paths to settled voxels are final, so the rest of the free space changes nothing.
  std::vector<VoxelIndex> wanted;
  const VoxelBlockRange& range = context_.map->range();
  for (const int i : frontiers) {
    const VoxelIndex fv = lattice.indexOf(cache_[static_cast<std::size_t>(i)].position_m);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const VoxelIndex v = fv + VoxelIndex(dx, dy, dz);
          if (range.contains(v) && checker.isFree(lattice.center(v))) wanted.push_back(v);
        }
      }
    }
  }
  const FreeSpaceSearch search(checker, here, wanted);
  struct Option {
    double score;
    int node;
    VoxelIndex voxel;
  };
  std::vector<Option> options;
  for (const int i : frontiers) {
    const Vec3& f = cache_[static_cast<std::size_t>(i)].position_m;
    const VoxelIndex fv = lattice.indexOf(f);
    double best_len = std::numeric_limits<double>::infinity();
    VoxelIndex best_v = fv;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const VoxelIndex v = fv + VoxelIndex(dx, dy, dz);
          if (!search.reached(v)) continue;
          const double len = search.distance_m(v) + (lattice.center(v) - f).norm();
          if (len < best_len && checker.segmentFree(lattice.center(v), f)) {
            best_len = len;
            best_v = v;
          }
        }
      }
    }
    if (!std::isfinite(best_len)) continue;
    // The paper's choice: gain discounted by the path length.
    options.push_back(
        {cache_[static_cast<std::size_t>(i)].gain * std::exp(-params_.lambda * best_len), i,
         best_v});
  }
  std::stable_sort(options.begin(), options.end(),
                   [](const Option& a, const Option& b) { return a.score > b.score; });
  std::set<int> rejected;
  for (const Option& o : options) {
    if (static_cast<int>(rejected.size()) >= params_.max_global_candidates || stop()) break;
    const int target = o.node;
    std::vector<Vec3> points = shortcutPath(checker, search.pathTo(o.voxel));
    // Ends on the frontier node itself, facing its best sector, so its gain is looked at (the
    // code stops within tolerance, facing the way it came: see docs/baselines.md).
    const Cached& goal = cache_[static_cast<std::size_t>(target)];
    points.push_back(goal.position_m);
    std::vector<Pose> poses = travelPoses(request.current, points);
    poses.back().yaw_rad = goal.yaw_rad;
    const auto profile =
        safeFlownProfile(context_, *tight_, params_.motion, params_.threat, request, poses);
    if (!profile) {
      rejected.insert(target);
      continue;
    }
    // Once looked at from its own pose, the node stops being a frontier whatever its cached
    // gain (the re-evaluation would find it seen; this makes sure the robot never comes back).
    cache_[static_cast<std::size_t>(target)].gain = std::min(goal.gain, params_.frontier_gain);
    result.status = PlanningStatus::kTrajectory;
    result.trajectory.waypoints = poses;
    result.trajectory.expected_time_s = profile->duration_s();
    result.trajectory.score = o.score;
    result.stats.emplace_back("frontiers", static_cast<double>(frontiers.size()));
    last_path_ = poses;
    return result;
  }
  if (options.empty()) {
    result.status = PlanningStatus::kNoProgress;
    result.message = "aep: no cached frontier is reachable";
  } else {
    result.status = stop() ? PlanningStatus::kTimeout : PlanningStatus::kNoSafePath;
    result.message = "aep: every path to the nearest frontiers is threatened or blocked";
  }
  return result;
}

}  // namespace dep
