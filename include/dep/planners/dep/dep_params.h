#pragma once
/// @file Parameters of the Dynamic Exploration Planner (paper Table I, plus the values the paper
/// leaves open; docs/dep-planner.md says why each was chosen).

#include <string>

#include "dep/geometry/trajectory_time.h"
#include "dep/planning/gain_evaluator.h"
#include "dep/planning/obstacle_predictor.h"
#include "dep/planning/param_set.h"
#include "dep/planning/trajectory_optimizer.h"

namespace dep {

/// How DEP keeps out of people's way beyond the paper's replanning (docs/dep-planner.md,
/// "People"). Walkers ignore the drone and walk faster than it flies, so once the tracker has
/// confirmed a person the search prices path length by exposure: flying with the robot box's
/// bottom below head height over the local floor (the people layer) costs `layer_cost` per metre,
/// and doing so near where people have been seen walking costs `trace_cost` per metre. Paths then
/// go over heads where the space allows and cross walking routes where they are short.
struct PeopleParams {
  bool enabled = true;  ///< default on (docs/dep-planner.md has the measurements)
  /// Tallest person expected above the floor [m], default 1.8 (the tracker's boxes are lower
  /// bounds: people are often only partly in view).
  double height_m = 1.8;
  /// Gap between the bare robot box and a head [m], default 0.25: the tracker pads a seen head by
  /// 0.1 and the threat check keeps threat.vertical_margin_m (0.1) above that.
  double clearance_m = 0.25;
  double layer_cost = 2.0;  ///< cost per metre in the people layer, default 2 (>= 1)
  /// Cost per metre in the layer near a trace, default 30 (>= layer_cost): high enough that paths
  /// cross a walking route the short way instead of following it.
  double trace_cost = 30.0;
  /// Horizontal distance from a seen person's centre within which the robot's centre is "near the
  /// trace" [m], default 0.9 (half a body 0.25 + half the robot 0.25 + 0.4).
  double trace_radius_m = 0.9;
  /// A moving track also marks its route ahead and behind along its velocity, this far [m],
  /// default 3 (people walk straight lines for a while; the route is where they come back).
  double trace_extend_m = 3.0;
  /// Once people are seen, keep the layer just over their heads sampled (DepPlanner::headFill),
  /// default true.
  bool head_layer = true;

  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix) const;
};

/// How escapes from moving obstacles are scored (DepPlanner::evade, docs/dep-planner.md).
struct EvadeParams {
  /// An escape keeps this far beyond threat.margin_m out of the obstacles' lanes where it can
  /// [m], default 0.3.
  double safe_gap_m = 0.3;
  /// ... and this far beyond threat.vertical_margin_m over or under them [m], default 0.1.
  double vertical_gap_m = 0.1;
  /// A track may move up to this fraction slower or faster than its speed estimate, default 0.5.
  double speed_spread = 0.5;
  /// ... and a moving track may walk at least this fast [m/s], default 1.0 (a brisk walk; young
  /// tracks' estimates run low).
  double top_speed_mps = 1.0;
  /// When no way out beats hovering, the robot turns in place to face the nearest moving
  /// obstacle out of view (a ghost's interval, a coasting track) within this range, so the camera
  /// can see it clear or find the person [m], default 0 (off; 0 hovers facing where it did).
  double look_range_m = 0.0;

  /// Throws ConfigError naming the field (prefixed by `prefix`): safe_gap_m in [0, 10],
  /// vertical_gap_m in (0, 10], speed_spread in [0, 1], top_speed_mps in [0, 10],
  /// look_range_m in [0, 100].
  void validate(const std::string& prefix) const;
};

/// Every setting of DepPlanner. Defaults are the paper's values (Table I) where it gives one,
/// except lambda0 (0.25; Table I's 0.5 is in paper()).
struct DepParams {
  // --- Incremental roadmap (Alg. 1-2) ---
  double d_min_m = 0.8;  ///< minimum distance between nodes [m], default 0.8 (Table I)
  double d_max_m = 1.5;  ///< maximum edge length [m], default 1.5 (Table I)
  int n_max = 50;        ///< consecutive too-close samples that mean "saturated", default 50
  /// Half side of the local sampling region around the robot in x and y [m], default 4.0 (the
  /// sensor range: the region the last frames can have revealed); z spans the bounds.
  double local_half_xy_m = 4.0;
  /// Draws that land on a robot box that is not free, per stage, before the stage gives up,
  /// default 2000. Samples are drawn from known-free voxels, so these are rare; the cap only
  /// guarantees termination (the reference code loops forever when no valid point exists).
  int max_invalid_draws = 2000;
  /// After sampling, give every known-free voxel where the robot box fits a node within d_min_m
  /// (docs/dep-planner.md: saturation alone leaves late-revealed doorways without nodes), default
  /// on. Not in the paper.
  bool gap_fill = true;

  // --- Node gain (Eq. 1) and the update rule ---
  GainParams gain;  ///< yaw bins 32, gain range 3.0 m (< 4 m sensor range), weights [1, 2, 4]
  /// S_n: nodes within this distance of the last trajectory are re-evaluated [m], default 2.0.
  double update_radius_m = 2.0;
  /// Nodes of S_n closer than this to the last trajectory are set to zero without evaluation
  /// [m], default 0.5 (the reference code's value).
  double zero_distance_m = 0.5;
  /// Nodes of S_n whose gain is below this are set to zero without evaluation, default 10
  /// (weighted voxels: about one 0.2 m voxel in 50 of a node's view).
  double zero_gain = 10.0;

  // --- Trajectory generation (Eq. 2-3) ---
  /// Goal candidates: Gain >= lambda0 * Gain_max; default 0.25, not Table I's 0.5 (paper()):
  /// with 0.5 a room's last pockets drop out of the candidates as soon as a far frontier promises
  /// twice their gain, and the robot flies back for them later. With the island links, 0.25 ended
  /// 120 of 120 runs complete at 0.955 or more, sooner in 9 of 12 scenarios (docs/dep-planner.md).
  double lambda0 = 0.25;
  double lambda_replan = 0.8;  ///< lambda when replanning around moving obstacles, default 0.8
  /// Nodes with a gain below this are never goals; when no reachable node reaches it the
  /// exploration is complete. Default 400 weighted voxels (about 3 m^3 of unknown space, or 100
  /// surface-unknown voxels): in the cafe, 60 left runs chasing unobservable pockets for 130-460
  /// s after coverage stopped growing; 400 ends them within 30 s at 98.9-99.2% coverage.
  double min_goal_gain = 400.0;
  /// The search with the bare robot box (no safety margin: a narrow door) runs when nothing worth
  /// a trip is reachable with the margin, and also, with this factor > 0, whenever the margin
  /// search's best gain is reachable: its tree is taken if it reaches a node with more than this
  /// many times that gain. Default 2 (docs/dep-planner.md: office seed 1 left a room behind a
  /// narrow door, gain 5,590, for 900 s while it picked pockets of 500-1,300); 0 = fallback only.
  double tight_gain_factor = 2.0;
  /// Candidate paths whose intermediate nodes have stale gains are re-scored after refreshing
  /// them; this many of the best-scoring paths are refreshed, default 3.
  int rescore_top = 3;
  /// Nodes within this distance of the robot may serve as the path's first node [m], default
  /// 2.0 (the current position is joined to them by a collision-checked segment).
  double start_radius_m = 2.0;
  MotionModelParams motion;  ///< must match the vehicle's (default corner tolerance 0.05 m)

  // --- Termination ---
  /// Complete after this many consecutive iterations without a new node, default 10.
  int termination_iterations = 10;
  /// The low-yield rule (not in the paper): a trajectory flown to its goal that made fewer
  /// voxels known than low_yield_ratio times the gain it was chosen for (weighted voxels), and
  /// fewer than low_yield_fraction of the voxels known when it was planned, shows that what its
  /// goal saw is not observable from there (inside furniture, behind surfaces seen edge-on):
  /// the goal and every node within low_yield_radius_m of it are zeroed. Default 0.1; 0 turns
  /// the rule off.
  double low_yield_ratio = 0.1;
  double low_yield_fraction = 0.005;  ///< default 0.005 (0.5 %)
  double low_yield_radius_m = 1.0;    ///< default 1.0 m (nodes that close share the view)
  /// Complete once the known part of the space the robot could still get to (the
  /// ReachableCensus of the map at the robot) is at least this fraction (not in the paper): the
  /// planner's own coverage estimate. The last per cent of a map takes minutes of mop-up trips
  /// for a few voxels each; this ends the run when the map says little is left. In [0, 1], 0
  /// turns it off; default 0.959 (docs/dep-planner.md: 0.955 until session 26, when
  /// census_close_reach made the estimate overshoot the truth by up to a point, where a person's
  /// returns cap columns beside an unseen floor; with 0.959 every run of 190 ended at 0.952 or
  /// more).
  double complete_known_fraction = 0.959;
  /// Where nothing reachable is worth a goal, even through narrow doors, evaluate the nodes no
  /// edge joins to the robot's part of the roadmap (a room seen through a door no straight edge
  /// passes), and join those worth a goal by the bare robot box's shortest path through known
  /// free space before the run is called complete (not in the paper; docs/dep-planner.md).
  /// Default true.
  bool link_islands = true;
  /// The slow-growth stop (not in the paper): also complete once the estimate is at least
  /// slow_known_fraction and the map grew by fewer voxels than slow_growth times the census
  /// region over the last slow_window_s of simulated time. The last few per cent of a map come
  /// slowly, a voxel here and there on long trips; when the map says it is nearly done and the
  /// camera has stopped finding anything, the run ends (docs/dep-planner.md). The fraction in
  /// [0, 1] (0 turns the rule off), the growth in [0, 1], the window > 0 s; defaults 0 (off),
  /// 0.003 and 20 s.
  double slow_known_fraction = 0.0;
  double slow_growth = 0.003;
  double slow_window_s = 20.0;
  /// The reveal stop (not in the paper): also complete once the estimate is at least
  /// reveal_known_fraction and the map grew by reveal_growth to reveal_growth_max times the
  /// census region over the last reveal_window_s of simulated time. A map's last per cent comes
  /// as a creep of small finds with a jump now and then, when a goal's view opens a pocket; a
  /// run that stops on the creep is late by the creep's length, one that stops just after a
  /// jump is not, so just after a jump a slightly lower estimate than complete_known_fraction is
  /// taken. Growth beyond reveal_growth_max is a room opening, not a pocket: the map, and the
  /// estimate with it, is still changing fast. The fractions in [0, 1] (reveal_known_fraction 0
  /// turns the rule off; reveal_growth_max >= reveal_growth), the window > 0 s; defaults 0.955,
  /// 0.01, 0.03 and 50 s, chosen by replay on 240 runs (docs/dep-planner.md).
  double reveal_known_fraction = 0.955;
  double reveal_growth = 0.01;
  double reveal_growth_max = 0.03;
  double reveal_window_s = 50.0;
  /// The census takes unknown voxels within this many voxels of an occupied one as occupied
  /// (CensusOptions::close_unknown_voxels), in [0, 10], default 1: an unseen patch of a floor or
  /// a wall no more than two voxels across then does not open the inside of a solid to the
  /// estimate (docs/dep-planner.md).
  int census_close_voxels = 1;
  /// The census also takes unknown voxels under an occupied one seen from above, down to the
  /// grid's bottom with no known voxel between, as occupied (CensusOptions::close_feet), default
  /// true: the unseen
  /// faces of what stands on the floor (a stage, seating tiers, the foot of a rock wall) then do
  /// not open its inside to the estimate (docs/dep-planner.md).
  bool census_close_feet = true;
  /// The same upwards (CensusOptions::close_tops), default true: the space above a roof seen only
  /// from below (a tunnel's roof slabs reaching above the bounds) is not counted as unseen.
  bool census_close_tops = true;
  /// With the column rules, a free voxel some ray has ended in caps a run as an occupied one
  /// does (CensusOptions::hit_caps), default false: a top lying inside its voxel layer, read as a
  /// patchwork of hits and grazing misses, then does not open the solid under it to the estimate.
  /// The estimate gets closer to the truth, but over 20 auditorium seeds the runs did not end
  /// sooner (docs/dep-planner.md).
  bool census_hit_caps = false;
  /// With the column rules, a column unknown from the grid's end as far as a run closed within
  /// this many columns sideways is closed as far (CensusOptions::close_reach_voxels), in [0, 10],
  /// default 2 (0 = off): a seen top then goes on under an unseen strip beside it, such as the
  /// auditorium's walkway along its back wall (docs/dep-planner.md: over 190 runs, 31 late stops
  /// became 23, with complete_known_fraction 0.959).
  int census_close_reach = 2;
  /// The dark guard (census_dark_fraction) also judges what the column rules cut off: the open
  /// census then drops them too. Default false: the open census keeps them, and only what the
  /// closing by census_close_voxels seals is judged. The column rules close unknown runs only, so
  /// what they cut off is dark but for its edges; judged with it, the auditorium's tiers (1.0-1.2
  /// % of the sealed part known free, pockets between seat rows) kept the closed census from
  /// ending runs (docs/dep-planner.md).
  bool census_guard_columns = false;
  /// The closed census may end a run only if at most this fraction of what the closing cut off
  /// is known free (dark: space no ray has entered, the inside of a solid); in
  /// [0, 1], default 0.01. Otherwise only the open census counts (docs/dep-planner.md).
  double census_dark_fraction = 0.01;
  /// Where the gain rule would end the run while the census says a tenth of the reachable space
  /// is still unseen, goals down to unseen_goal_factor * min_goal_gain are taken (not in the
  /// paper; docs/dep-planner.md): a passage seen only end-on through its mouth, or a room seen
  /// through a door, promises little to any node. The estimate the stop reads (the larger of the
  /// open census and, where what it sealed off is dark, the closed one) must lie in
  /// [unseen_known_min, unseen_known_max) and the open census must confirm it (at most
  /// unseen_open_gap below). Below unseen_known_min the census is taken to leak (a flood through
  /// an unseen patch into the inside of a solid, as in the auditorium's tiers: 0.77-0.80 there
  /// at 99 % coverage) rather than to count real space. From unseen_known_max to the stop's
  /// complete_known_fraction the gain rule has the say: there the census agrees with the truth to
  /// a point (office: 0.948 against 0.953), and what is left is what no node sees.
  /// unseen_goal_factor in (0, 1] (1 turns it off), default 0.5; the bounds and the gap in
  /// [0, 1], defaults 0.82, 0.93 and 0.03.
  double unseen_goal_factor = 0.5;
  double unseen_known_min = 0.82;
  double unseen_known_max = 0.93;
  double unseen_open_gap = 0.03;
  /// A goal needs this much room beyond the safety margin above and below the bare robot box,
  /// free of occupied voxels (as CollisionParams::vertical_extra_m, for goals only; sideways the
  /// bare box is enough) [m], default 0.1; 0 turns it off. A goal just over a wall or fence top
  /// seen edge-on sits in the top's voxel, which the map often calls free.
  double goal_vertical_extra_m = 0.1;

  // --- ESDF-based refinement (Eq. 4-5) ---
  bool refine = true;                   ///< run the refinement, default on
  TrajectoryOptimizerParams optimizer;  ///< w_t = w_d = 0.5, box 0.5 m, evaluation budget

  // --- Moving obstacles ---
  /// How far ahead and with what clearance paths are checked against tracked obstacles.
  ThreatParams threat;
  /// When no goal can be reached safely, flee to a node within this path distance [m], default 4.
  double evade_radius_m = 4.0;
  /// A replan request this long or longer after the last exploration iteration gets a full
  /// iteration instead (sampling, gain updates, candidates checked against the tracked
  /// obstacles, an escape if none is safe) [s] (not in the paper). Replans neither sample nor
  /// update gains: a robot whose every trajectory is cut short by people passing never grows its
  /// roadmap otherwise (uav_corridor seeds 7 and 10 replanned for an hour at 12 % coverage).
  /// Default 30; 0 turns it off.
  double explore_every_s = 30.0;
  /// A goal whose trajectories were cut short (threatened or blocked in flight) this many times
  /// within hold_window_s is put on hold for hold_s: goals within hold_radius_m of it are not
  /// candidates then, unless nothing else is. People who cross one spot on a cycle otherwise draw
  /// the robot into their lane again and again (a dep-noopt uav_corridor run: 150 contacts with
  /// the same walker, one every 20 s; docs/dep-planner.md). Default 3; 0 turns it off.
  int hold_cuts = 3;
  double hold_window_s = 60.0;  ///< [s], default 60
  double hold_s = 30.0;         ///< [s], default 30
  double hold_radius_m = 1.0;   ///< [m], default 1
  EvadeParams evade;            ///< how escapes are scored (not in the paper)
  PeopleParams people;          ///< exposure pricing once people are seen (not in the paper)

  /// The defaults with the paper's Table I values: lambda0 0.5 (the only default that differs).
  static DepParams paper();
  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "dep") const;
  /// Defaults overridden by `params` (keys without the "dep." prefix, e.g. "gain.range_m");
  /// validated. Throws ConfigError for a bad value or an unknown key.
  static DepParams fromParams(const ParamSet& params);
  /// Every field as text, keys as fromParams() reads them.
  [[nodiscard]] ParamSet toParams() const;
};

}  // namespace dep
