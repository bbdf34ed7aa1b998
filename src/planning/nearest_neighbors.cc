#include "dep/planning/nearest_neighbors.h"

#include <algorithm>
#include <cmath>
#include <limits>
// nanoflann 1.4's dynamic index copies empty trees whose bounding box is not yet set; GCC 12 flags
// that copy (harmless: the box is written before it is read).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "dep/core/config_error.h"

namespace dep {

namespace {

// The one distance function both implementations use, so their answers agree bit for bit.
inline double squaredDistance(const double* a, const Vec3& b) {
  const double dx = a[0] - b.x();
  const double dy = a[1] - b.y();
  const double dz = a[2] - b.z();
  return dx * dx + dy * dy + dz * dz;
}

struct Candidate {
  double d2;
  PointId id;
};

inline bool before(const Candidate& a, const Candidate& b) {
  return a.d2 < b.d2 || (a.d2 == b.d2 && a.id < b.id);
}

void toNeighbors(const std::vector<Candidate>& c, std::vector<Neighbor>& out) {
  out.clear();
  out.reserve(c.size());
  for (const Candidate& x : c) out.push_back({x.id, std::sqrt(x.d2)});
}

void checkFinite(const Vec3& p) {
  if (!p.allFinite()) throw std::invalid_argument("NearestNeighbors: point is not finite");
}

// Pruning bound handed to nanoflann: slightly above the exact bound, so points tied with the bound
// are still offered to the result set despite the rounding in nanoflann's incremental box
// distances; the result sets then apply the exact comparison.
inline double slack(double d2) {
  return d2 * (1.0 + 1e-12) + std::numeric_limits<double>::denorm_min();
}

}  // namespace

std::vector<Neighbor> NearestNeighbors::kNearest(const Vec3& q, std::size_t k) const {
  std::vector<Neighbor> out;
  doKNearest(q, k, out);
  return out;
}

std::vector<Neighbor> NearestNeighbors::radius(const Vec3& q, double radius_m) const {
  std::vector<Neighbor> out;
  doRadius(q, radius_m, out);
  return out;
}

// ---------------------------------------------------------------------------------------------
// LinearNeighbors

struct LinearNeighbors::Impl {
  std::vector<PointId> ids;
  std::vector<Vec3> points;
  std::unordered_map<PointId, std::size_t> slot;  // id -> position in ids/points
};

LinearNeighbors::LinearNeighbors() : impl_(std::make_unique<Impl>()) {}
LinearNeighbors::~LinearNeighbors() = default;

void LinearNeighbors::doAdd(PointId id, const Vec3& p) {
  checkFinite(p);
  if (!impl_->slot.emplace(id, impl_->ids.size()).second) {
    throw std::invalid_argument("NearestNeighbors: duplicate id " + std::to_string(id));
  }
  impl_->ids.push_back(id);
  impl_->points.push_back(p);
}

bool LinearNeighbors::doRemove(PointId id) {
  const auto it = impl_->slot.find(id);
  if (it == impl_->slot.end()) return false;
  const std::size_t s = it->second;
  impl_->slot.erase(it);
  const std::size_t last = impl_->ids.size() - 1;
  if (s != last) {
    impl_->ids[s] = impl_->ids[last];
    impl_->points[s] = impl_->points[last];
    impl_->slot[impl_->ids[s]] = s;
  }
  impl_->ids.pop_back();
  impl_->points.pop_back();
  return true;
}

void LinearNeighbors::doClear() {
  impl_->ids.clear();
  impl_->points.clear();
  impl_->slot.clear();
}

std::size_t LinearNeighbors::doSize() const { return impl_->ids.size(); }

bool LinearNeighbors::doContains(PointId id) const { return impl_->slot.count(id) != 0; }

Vec3 LinearNeighbors::doPoint(PointId id) const {
  const auto it = impl_->slot.find(id);
  if (it == impl_->slot.end()) {
    throw std::out_of_range("NearestNeighbors: no point with id " + std::to_string(id));
  }
  return impl_->points[it->second];
}

std::optional<Neighbor> LinearNeighbors::doNearest(const Vec3& q) const {
  if (impl_->ids.empty()) return std::nullopt;
  Candidate best{std::numeric_limits<double>::infinity(), 0};
  const double qa[3] = {q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < impl_->ids.size(); ++i) {
    const Candidate c{squaredDistance(qa, impl_->points[i]), impl_->ids[i]};
    if (i == 0 || before(c, best)) best = c;
  }
  return Neighbor{best.id, std::sqrt(best.d2)};
}

void LinearNeighbors::doKNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const {
  // A local buffer keeps const queries safe to run concurrently.
  std::vector<Candidate> c;
  c.reserve(impl_->ids.size());
  const double qa[3] = {q.x(), q.y(), q.z()};
  for (std::size_t i = 0; i < impl_->ids.size(); ++i) {
    c.push_back({squaredDistance(qa, impl_->points[i]), impl_->ids[i]});
  }
  k = std::min(k, c.size());
  std::partial_sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c.end(), before);
  c.resize(k);
  toNeighbors(c, out);
}

void LinearNeighbors::doRadius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const {
  std::vector<Candidate> c;
  const double r2 = radius_m * radius_m;
  const double qa[3] = {q.x(), q.y(), q.z()};
  if (radius_m >= 0.0) {
    for (std::size_t i = 0; i < impl_->ids.size(); ++i) {
      const double d2 = squaredDistance(qa, impl_->points[i]);
      if (d2 <= r2) c.push_back({d2, impl_->ids[i]});
    }
  }
  std::sort(c.begin(), c.end(), before);
  toNeighbors(c, out);
}

// ---------------------------------------------------------------------------------------------
// KdTreeNeighbors

void KdTreeParams::validate(const std::string& prefix) const {
  if (leaf_size < 1 || leaf_size > 1000) {
    throw ConfigError(prefix + ".leaf_size",
                      "expected an integer in [1, 1000], got " + std::to_string(leaf_size));
  }
}

namespace {

// nanoflann's view of the points: internal index -> position (removed points stay, flagged by
// nanoflann's lazy deletion).
struct Dataset {
  std::vector<Vec3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::uint32_t idx, std::size_t dim) const { return points[idx][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*bb*/) const {
    return false;
  }
};

// Squared Euclidean distance through squaredDistance() (not nanoflann's own loop), so the tree and
// the linear scan compare identical numbers.
struct SquaredL2 {
  using ElementType = double;
  using DistanceType = double;
  const Dataset& data;
  explicit SquaredL2(const Dataset& d) : data(d) {}
  double evalMetric(const double* a, std::uint32_t b, std::size_t /*size*/) const {
    return squaredDistance(a, data.points[b]);
  }
  template <typename U, typename V>
  double accum_dist(const U a, const V b, std::size_t /*dim*/) const {
    return (a - b) * (a - b);
  }
};

using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<SquaredL2, Dataset, 3, std::uint32_t>;

// Keeps the k best candidates by (squared distance, id).
class KBestSet {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;

  KBestSet(std::size_t k, const std::vector<PointId>& ids, std::vector<Candidate>& best)
      : k_(k), ids_(ids), best_(best) {
    best_.clear();
  }
  [[nodiscard]] std::size_t size() const { return best_.size(); }
  [[nodiscard]] bool full() const { return best_.size() == k_; }
  bool addPoint(double d2, std::uint32_t index) {
    const Candidate c{d2, ids_[index]};
    if (full() && !before(c, best_.back())) return true;
    if (full()) best_.pop_back();
    auto it = best_.end();
    while (it != best_.begin() && before(c, *(it - 1))) --it;
    best_.insert(it, c);
    return true;
  }
  [[nodiscard]] double worstDist() const {
    return full() ? slack(best_.back().d2) : std::numeric_limits<double>::max();
  }

 private:
  std::size_t k_;
  const std::vector<PointId>& ids_;
  std::vector<Candidate>& best_;
};

// Collects every point with squared distance <= r2.
class RadiusSet {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;

  RadiusSet(double r2, const std::vector<PointId>& ids, std::vector<Candidate>& found)
      : r2_(r2), bound_(slack(r2)), ids_(ids), found_(found) {
    found_.clear();
  }
  [[nodiscard]] std::size_t size() const { return found_.size(); }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(double d2, std::uint32_t index) {
    if (d2 <= r2_) found_.push_back({d2, ids_[index]});
    return true;
  }
  [[nodiscard]] double worstDist() const { return bound_; }

 private:
  double r2_;
  double bound_;
  const std::vector<PointId>& ids_;
  std::vector<Candidate>& found_;
};

}  // namespace

struct KdTreeNeighbors::Impl {
  explicit Impl(int leaf_size) : leaf(static_cast<std::size_t>(leaf_size)) { reset(); }
  void reset() {
    tree.reset();
    data.points.clear();
    ids.clear();
    index_of.clear();
    // Up to 2^31 insertions: one static tree per bit.
    tree = std::make_unique<Tree>(3, data, nanoflann::KDTreeSingleIndexAdaptorParams(leaf),
                                  std::size_t{1} << 31);
  }
  std::size_t leaf;
  Dataset data;                                         // must outlive `tree`
  std::vector<PointId> ids;                             // internal index -> id
  std::unordered_map<PointId, std::uint32_t> index_of;  // live id -> internal index
  std::unique_ptr<Tree> tree;
};

KdTreeNeighbors::KdTreeNeighbors(const KdTreeParams& params) : params_(params) {
  params_.validate();
  impl_ = std::make_unique<Impl>(params_.leaf_size);
}

KdTreeNeighbors::~KdTreeNeighbors() = default;

void KdTreeNeighbors::doAdd(PointId id, const Vec3& p) {
  checkFinite(p);
  if (impl_->data.points.size() >= (std::size_t{1} << 31)) {
    throw std::length_error("KdTreeNeighbors: too many insertions");
  }
  const auto index = static_cast<std::uint32_t>(impl_->data.points.size());
  if (!impl_->index_of.emplace(id, index).second) {
    throw std::invalid_argument("NearestNeighbors: duplicate id " + std::to_string(id));
  }
  impl_->data.points.push_back(p);
  impl_->ids.push_back(id);
  impl_->tree->addPoints(index, index);
}

bool KdTreeNeighbors::doRemove(PointId id) {
  const auto it = impl_->index_of.find(id);
  if (it == impl_->index_of.end()) return false;
  impl_->tree->removePoint(it->second);
  impl_->index_of.erase(it);
  return true;
}

void KdTreeNeighbors::doClear() { impl_->reset(); }

std::size_t KdTreeNeighbors::doSize() const { return impl_->index_of.size(); }

bool KdTreeNeighbors::doContains(PointId id) const { return impl_->index_of.count(id) != 0; }

Vec3 KdTreeNeighbors::doPoint(PointId id) const {
  const auto it = impl_->index_of.find(id);
  if (it == impl_->index_of.end()) {
    throw std::out_of_range("NearestNeighbors: no point with id " + std::to_string(id));
  }
  return impl_->data.points[it->second];
}

std::optional<Neighbor> KdTreeNeighbors::doNearest(const Vec3& q) const {
  if (impl_->index_of.empty()) return std::nullopt;
  std::vector<Candidate> best;
  best.reserve(2);
  KBestSet set(1, impl_->ids, best);
  const double qa[3] = {q.x(), q.y(), q.z()};
  impl_->tree->findNeighbors(set, qa, nanoflann::SearchParams());
  return Neighbor{best.front().id, std::sqrt(best.front().d2)};
}

void KdTreeNeighbors::doKNearest(const Vec3& q, std::size_t k, std::vector<Neighbor>& out) const {
  out.clear();
  if (k == 0 || impl_->index_of.empty()) return;
  std::vector<Candidate> best;
  best.reserve(std::min(k, impl_->index_of.size()) + 1);
  KBestSet set(k, impl_->ids, best);
  const double qa[3] = {q.x(), q.y(), q.z()};
  impl_->tree->findNeighbors(set, qa, nanoflann::SearchParams());
  toNeighbors(best, out);
}

void KdTreeNeighbors::doRadius(const Vec3& q, double radius_m, std::vector<Neighbor>& out) const {
  out.clear();
  if (!(radius_m >= 0.0) || impl_->index_of.empty()) return;
  std::vector<Candidate> found;
  RadiusSet set(radius_m * radius_m, impl_->ids, found);
  const double qa[3] = {q.x(), q.y(), q.z()};
  impl_->tree->findNeighbors(set, qa, nanoflann::SearchParams());
  std::sort(found.begin(), found.end(), before);
  toNeighbors(found, out);
}

}  // namespace dep
