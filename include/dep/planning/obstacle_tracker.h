#pragma once
/// @file Detects and tracks moving obstacles from depth frames and the occupancy map only.

#include <cstdint>
#include <string>
#include <vector>

#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/planning/obstacle_predictor.h"

namespace dep {

class OccupancyMap;

/// Parameters of the tracker (documented with their defaults in the definition).
struct ObstacleTrackerParams {
  // The tracker helper fills in the fields; every field has a default, a unit and a comment.
  /// Throws ConfigError naming the field (prefixed by `prefix`).
  void validate(const std::string& prefix = "tracker") const;
};

/// Per-frame figures of the tracker, for metrics and tests.
struct TrackerFrameStats {
  int dynamic_points = 0;  ///< depth returns classified as belonging to moving obstacles
  int clusters = 0;        ///< clusters formed from them this frame
  int tracks = 0;          ///< live tracks after the update (confirmed or not)
  int confirmed = 0;       ///< confirmed tracks after the update
};

/// Finds depth returns that lie where the map knows space to be free (something is there now that
/// was not before), clusters them, associates clusters with tracks over frames and estimates each
/// track's velocity. Call update() with every frame BEFORE integrating it into the map; it fills a
/// per-pixel mask of the returns it attributes to moving obstacles, which the session removes from
/// the frame (sets to NaN) before integration so people do not leave occupied trails in the map.
/// Deterministic. Never reads simulator truth.
class DynamicObstacleTracker final : public ObstaclePredictor {
 public:
  explicit DynamicObstacleTracker(const ObstacleTrackerParams& params = {});
  /// Processes one frame taken with `camera` at image.body_pose / image.stamp_s against `map` (as
  /// it was before this frame). `dynamic_mask` is resized to width*height and set to 1 for pixels
  /// attributed to moving obstacles, 0 elsewhere.
  TrackerFrameStats update(const DepthImage& image, const CameraModel& camera,
                           const OccupancyMap& map, std::vector<std::uint8_t>& dynamic_mask);
  [[nodiscard]] const std::vector<TrackedObstacle>& obstacles() const override;
  [[nodiscard]] Aabb predictBox(const TrackedObstacle& o, double time_s) const override;
  /// Every live track, confirmed or not (obstacles() holds the confirmed ones).
  [[nodiscard]] const std::vector<TrackedObstacle>& allTracks() const;
  [[nodiscard]] const ObstacleTrackerParams& params() const;
};

}  // namespace dep
