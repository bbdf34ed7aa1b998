#pragma once
/// @file Nearest-neighbour queries over a growing set of 3-D points with integer ids: a kd-tree
/// (nanoflann's dynamic index, for roadmaps that grow every iteration) and a brute-force linear
/// scan (the test oracle and the fastest choice below ~100 points).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dep/core/types.h"

namespace dep {

/// Identifier of a point in a NearestNeighbors set (chosen by the caller, e.g. a roadmap node id).
using PointId = std::int32_t;

/// One query answer: a point's id and its Euclidean distance to the query [m].
struct Neighbor {
  PointId id = 0;
  double distance_m = 0.0;
  /// Exact equality (same id, same distance bits): how the kd-tree is tested against the scan.
  friend bool operator==(const Neighbor&, const Neighbor&) = default;
};

/// A set of 3-D points with unique integer ids, answering nearest, k-nearest and radius queries.
///
/// Ordering contract, shared by every implementation so they give identical answers: distances
/// are compared through the squared distance dx*dx + dy*dy + dz*dz (evaluated in that order, in
/// double precision), ties are broken by the smaller id, and results are sorted by (squared
/// distance, id). `distance_m` is the square root of that squared distance. A radius query returns
/// the points with squared distance <= r*r. Const queries may run concurrently; add/remove may not.
class NearestNeighbors {
 public:
  /// An empty set.
  NearestNeighbors() = default;
  virtual ~NearestNeighbors() = default;
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  /// Adds point `p` under `id`. Throws std::invalid_argument if `id` is already present or `p`
  /// is not finite. Amortised O(log^2 n) for the kd-tree, O(1) for the linear scan.
  void add(PointId id, const Vec3& p) { doAdd(id, p); }
  /// Removes the point `id`; returns false if it was not present.
  bool remove(PointId id) { return doRemove(id); }
  /// Removes every point.
  void clear() { doClear(); }
  /// Number of points in the set.
  [[nodiscard]] std::size_t size() const { return doSize(); }
  /// True when the set holds no point.
  [[nodiscard]] bool empty() const { return doSize() == 0; }
  /// True if a point with this id is in the set.
  [[nodiscard]] bool contains(PointId id) const { return doContains(id); }
  /// The position stored for `id`; throws std::out_of_range if absent.
  [[nodiscard]] Vec3 point(PointId id) const { return doPoint(id); }

  /// The point nearest to `q` (smallest id among equidistant ones), or nothing if the set is empty.
  [[nodiscard]] std::optional<Neighbor> nearest(const Vec3& q) const { return doNearest(q); }
  /// The min(k, size()) points nearest to `q`, sorted (see the class comment), into `out`
  /// (cleared first; its capacity is reused).
  void kNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const {
    doKNearest(q, k, out);
  }
  /// As above, returning a new vector.
  [[nodiscard]] std::vector<Neighbor> kNearest(const Vec3& q, std::size_t k) const;
  /// Every point within `radius_m` of `q` (inclusive), sorted, into `out` (cleared first).
  void radius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const {
    doRadius(q, radius_m, out);
  }
  /// As above, returning a new vector.
  [[nodiscard]] std::vector<Neighbor> radius(const Vec3& q, double radius_m) const;

 private:
  virtual void doAdd(PointId id, const Vec3& p) = 0;
  virtual bool doRemove(PointId id) = 0;
  virtual void doClear() = 0;
  [[nodiscard]] virtual std::size_t doSize() const = 0;
  [[nodiscard]] virtual bool doContains(PointId id) const = 0;
  [[nodiscard]] virtual Vec3 doPoint(PointId id) const = 0;
  [[nodiscard]] virtual std::optional<Neighbor> doNearest(const Vec3& q) const = 0;
  virtual void doKNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const = 0;
  virtual void doRadius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const = 0;
};

/// Brute force: every query scans all points. O(n) per query, O(1) add/remove. The oracle for the
/// kd-tree tests, and a sensible choice for very small sets.
class LinearNeighbors final : public NearestNeighbors {
 public:
  /// An empty set.
  LinearNeighbors();
  ~LinearNeighbors() override;

 private:
  struct Impl;
  void doAdd(PointId id, const Vec3& p) override;
  bool doRemove(PointId id) override;
  void doClear() override;
  [[nodiscard]] std::size_t doSize() const override;
  [[nodiscard]] bool doContains(PointId id) const override;
  [[nodiscard]] Vec3 doPoint(PointId id) const override;
  [[nodiscard]] std::optional<Neighbor> doNearest(const Vec3& q) const override;
  void doKNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const override;
  void doRadius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const override;
  std::unique_ptr<Impl> impl_;
};

/// Parameters of the kd-tree.
struct KdTreeParams {
  /// Points per leaf, default 10 (nanoflann's default; 5-20 changes query times by < 20%).
  int leaf_size = 10;

  /// Throws ConfigError naming the field (prefixed by `prefix`): leaf_size in [1, 1000].
  void validate(const std::string& prefix = "kdtree") const;
};

/// A kd-tree over the points (nanoflann's KDTreeSingleIndexDynamicAdaptor: a logarithmic forest of
/// static trees, so adding a point costs amortised O(log^2 n) and never rebuilds the whole set;
/// removal is lazy). Queries are exact, O(log n) typical.
class KdTreeNeighbors final : public NearestNeighbors {
 public:
  /// Throws ConfigError for bad params.
  explicit KdTreeNeighbors(const KdTreeParams& params = {});
  ~KdTreeNeighbors() override;

 private:
  struct Impl;
  void doAdd(PointId id, const Vec3& p) override;
  bool doRemove(PointId id) override;
  void doClear() override;
  [[nodiscard]] std::size_t doSize() const override;
  [[nodiscard]] bool doContains(PointId id) const override;
  [[nodiscard]] Vec3 doPoint(PointId id) const override;
  [[nodiscard]] std::optional<Neighbor> doNearest(const Vec3& q) const override;
  void doKNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const override;
  void doRadius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const override;
  KdTreeParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dep
