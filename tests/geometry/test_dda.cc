// DDA against a brute-force segment-vs-voxel test.
//
// Oracle: voxel i (half-open box [i*res, (i+1)*res) per axis) belongs to the segment iff the box
// contains a point of the closed segment [from, to], decided per axis with interval arithmetic on
// the segment parameter t. traverseSegment's contract (dda.h): it visits exactly those voxels,
// plus, where the segment crosses a lattice edge or corner exactly, the face-connecting voxels it
// steps through one axis at a time (+ axes before - axes, then x, y, z), which only touch the
// segment on their boundary.
// - Random segments at resolution 0.2 (ties have probability zero): exact set equality.
// - Axis-aligned segments, also lying exactly in face planes (resolution 0.25, exact binary
//   coordinates): exact set equality (a face-plane segment belongs to the + side voxel).
// - Segments through lattice corners/edges (resolution 0.25, lattice-point ends, exact ties):
//   every oracle voxel visited, every extra voxel within 1e-9 of the segment, face-connected,
//   1 + Manhattan voxels.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>
#include <vector>

#include "dep/core/rng.h"
#include "dep/geometry/dda.h"

namespace dep {
namespace {

using Key = std::tuple<int, int, int>;
Key key(const VoxelIndex& i) { return {i.x(), i.y(), i.z()}; }

struct Bound {
  double t;
  bool open;
};

// True if the half-open voxel box contains a point of the closed segment; with min_len > 0, only
// if it contains a piece of parameter length > min_len (robust against rounding at near-ties).
bool bruteContains(const VoxelLattice& lat, const VoxelIndex& i, const Vec3& from, const Vec3& to,
                   double min_len = 0.0) {
  const Vec3 d = to - from;
  Bound lo{0.0, false};
  Bound hi{1.0, false};
  for (int a = 0; a < 3; ++a) {
    const double b0 = i[a] * lat.resolution();
    const double b1 = (i[a] + 1) * lat.resolution();
    if (d[a] == 0.0) {
      if (!(from[a] >= b0 && from[a] < b1)) return false;
      continue;
    }
    // b0 <= from + t d < b1.
    Bound l, h;
    if (d[a] > 0.0) {
      l = {(b0 - from[a]) / d[a], false};
      h = {(b1 - from[a]) / d[a], true};
    } else {
      l = {(b1 - from[a]) / d[a], true};
      h = {(b0 - from[a]) / d[a], false};
    }
    if (l.t > lo.t || (l.t == lo.t && l.open)) lo = l;
    if (h.t < hi.t || (h.t == hi.t && h.open)) hi = h;
  }
  if (min_len > 0.0) return hi.t - lo.t > min_len;
  return lo.t < hi.t || (lo.t == hi.t && !lo.open && !hi.open);
}

std::set<Key> bruteForce(const VoxelLattice& lat, const Vec3& from, const Vec3& to,
                         double min_len = 0.0) {
  std::set<Key> out;
  const VoxelIndex a = lat.indexOf(from);
  const VoxelIndex b = lat.indexOf(to);
  const VoxelIndex lo = a.cwiseMin(b) - VoxelIndex::Ones();
  const VoxelIndex hi = a.cwiseMax(b) + VoxelIndex::Ones();
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        if (bruteContains(lat, {x, y, z}, from, to, min_len)) out.insert({x, y, z});
      }
    }
  }
  return out;
}

double segmentBoxDistance(const Aabb& box, const Vec3& from, const Vec3& to) {
  // The distance is convex in t: ternary search is enough for a test.
  double a = 0.0, b = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double m1 = a + (b - a) / 3.0, m2 = b - (b - a) / 3.0;
    if (box.distance(from + m1 * (to - from)) < box.distance(from + m2 * (to - from))) {
      b = m2;
    } else {
      a = m1;
    }
  }
  return box.distance(from + 0.5 * (a + b) * (to - from));
}

std::vector<VoxelIndex> traverse(const VoxelLattice& lat, const Vec3& from, const Vec3& to) {
  std::vector<VoxelIndex> out;
  traverseSegment(lat, from, to, [&](const VoxelIndex& i) { out.push_back(i); });
  return out;
}

void expectWellFormed(const VoxelLattice& lat, const std::vector<VoxelIndex>& seq, const Vec3& from,
                      const Vec3& to) {
  ASSERT_FALSE(seq.empty());
  EXPECT_EQ(seq.front(), lat.indexOf(from));
  EXPECT_EQ(seq.back(), lat.indexOf(to));
  const VoxelIndex e = lat.indexOf(to) - lat.indexOf(from);
  EXPECT_EQ(static_cast<int>(seq.size()), 1 + e.cwiseAbs().sum());
  for (std::size_t k = 1; k < seq.size(); ++k) {
    const VoxelIndex step = seq[k] - seq[k - 1];
    EXPECT_EQ(step.cwiseAbs().sum(), 1) << "not face-connected at " << k;
    for (int a = 0; a < 3; ++a) {
      if (step[a] != 0) {
        EXPECT_EQ(step[a] > 0, e[a] > 0) << "moved away from the end voxel";
      }
    }
  }
}

TEST(Dda, RandomSegmentsMatchBruteForceExactly) {
  const VoxelLattice lat(0.2);
  Rng rng(1);
  for (int n = 0; n < 2000; ++n) {
    const Vec3 from(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const double len = n % 4 == 0 ? rng.uniform(0.0, 0.3) : rng.uniform(0.0, 5.0);
    Vec3 dir(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
    const Vec3 to = from + len * dir.normalized();
    const std::vector<VoxelIndex> seq = traverse(lat, from, to);
    expectWellFormed(lat, seq, from, to);
    std::set<Key> got;
    for (const VoxelIndex& i : seq) got.insert(key(i));
    EXPECT_EQ(got.size(), seq.size()) << "a voxel was visited twice";
    EXPECT_EQ(got, bruteForce(lat, from, to)) << "segment " << n;
  }
}

TEST(Dda, AxisAlignedAndFacePlaneSegmentsMatchBruteForce) {
  const VoxelLattice lat(0.25);
  Rng rng(2);
  for (int n = 0; n < 600; ++n) {
    // Coordinates on a 1/16 grid, so some lie exactly on voxel faces (multiples of 0.25).
    const auto q = [&](double lo, double hi) {
      return std::round(rng.uniform(lo, hi) * 16.0) / 16.0;
    };
    const Vec3 from(q(-2, 2), q(-2, 2), q(-2, 2));
    Vec3 to = from;
    const int axis = static_cast<int>(rng.uniformIndex(3));
    to[axis] = q(-2, 2);
    if (n % 3 == 0) to[(axis + 1) % 3] = q(-2, 2);  // in an axis plane, diagonal
    const std::vector<VoxelIndex> seq = traverse(lat, from, to);
    std::set<Key> got;
    for (const VoxelIndex& i : seq) got.insert(key(i));
    const std::set<Key> want = bruteForce(lat, from, to);
    expectWellFormed(lat, seq, from, to);
    if (n % 3 != 0) {
      EXPECT_EQ(got, want) << "segment " << n;
    } else {
      // Diagonal segments in a plane may pass exactly through lattice edges: superset rule.
      for (const Key& k : want) EXPECT_TRUE(got.count(k)) << "missed a voxel, segment " << n;
      for (const VoxelIndex& i : seq) {
        if (!want.count(key(i))) {
          EXPECT_LT(segmentBoxDistance(lat.voxelBox(i), from, to), 1e-9);
        }
      }
    }
  }
}

TEST(Dda, SegmentsThroughCornersVisitTouchedFaceConnectedVoxels) {
  const VoxelLattice lat(0.25);
  Rng rng(3);
  int extra_total = 0;
  for (int n = 0; n < 500; ++n) {
    const auto corner = [&]() {
      Vec3 c;
      for (int a = 0; a < 3; ++a) c[a] = (static_cast<double>(rng.uniformIndex(17)) - 8.0) * 0.25;
      return c;
    };
    const Vec3 from = corner();
    Vec3 to = corner();
    if (n % 2 == 0) {
      // A pure diagonal through a chain of corners.
      const double k = static_cast<double>(1 + rng.uniformIndex(6)) * 0.25;
      to = from + Vec3(n % 4 == 0 ? k : -k, k, n % 8 < 4 ? k : -k);
    }
    const std::vector<VoxelIndex> seq = traverse(lat, from, to);
    expectWellFormed(lat, seq, from, to);
    std::set<Key> got;
    for (const VoxelIndex& i : seq) got.insert(key(i));
    EXPECT_EQ(got.size(), seq.size());
    // Diagonals have exactly representable ties: the strict oracle. Other corner-to-corner
    // segments tie in exact arithmetic only, so only robustly crossed voxels are required.
    std::set<Key> want = bruteForce(lat, from, to, n % 2 == 0 ? 0.0 : 1e-9);
    if (n % 2 != 0) {
      want.insert(key(lat.indexOf(from)));
      want.insert(key(lat.indexOf(to)));
    }
    for (const Key& k : want) {
      EXPECT_TRUE(got.count(k)) << "missed a voxel, segment " << n << " from " << from.transpose()
                                << " to " << to.transpose() << " voxel " << std::get<0>(k) << " "
                                << std::get<1>(k) << " " << std::get<2>(k);
    }
    for (const VoxelIndex& i : seq) {
      if (want.count(key(i))) continue;
      ++extra_total;
      EXPECT_LT(segmentBoxDistance(lat.voxelBox(i), from, to), 1e-9)
          << "visited a voxel the segment does not touch";
    }
  }
  EXPECT_GT(extra_total, 0) << "the corner cases were not exercised";
}

TEST(Dda, TieOrder) {
  const VoxelLattice lat(1.0);
  // Crossing the corner (1,1,1) exactly, all axes positive: x, then y, then z.
  std::vector<VoxelIndex> seq = traverse(lat, Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5));
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq[1], VoxelIndex(1, 0, 0));
  EXPECT_EQ(seq[2], VoxelIndex(1, 1, 0));
  EXPECT_EQ(seq[3], VoxelIndex(1, 1, 1));
  // x moving towards -, y and z towards +: y and z step first, so the corner point (0, 1, 1)
  // lies in a visited voxel, (0, 1, 1).
  seq = traverse(lat, Vec3(0.5, 0.5, 0.5), Vec3(-0.5, 1.5, 1.5));
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq[1], VoxelIndex(0, 1, 0));
  EXPECT_EQ(seq[2], VoxelIndex(0, 1, 1));
  EXPECT_EQ(seq[3], VoxelIndex(-1, 1, 1));
}

TEST(Dda, EndOnLowerFaceDoesNotStepPast) {
  const VoxelLattice lat(0.25);
  // `to` lies exactly on the lower x face of its voxel, approached from above.
  const std::vector<VoxelIndex> seq = traverse(lat, Vec3(1.1, 0.1, 0.1), Vec3(0.5, 0.1, 0.1));
  EXPECT_EQ(seq.back(), VoxelIndex(2, 0, 0));
  EXPECT_EQ(seq.size(), 3u);
}

TEST(Dda, ZeroLengthAndEarlyStop) {
  const VoxelLattice lat(0.2);
  EXPECT_EQ(traverse(lat, Vec3(0.31, 0.1, -0.1), Vec3(0.31, 0.1, -0.1)).size(), 1u);
  int visited = 0;
  traverseSegment(lat, Vec3(0.1, 0.1, 0.1), Vec3(3.1, 0.1, 0.1), [&](const VoxelIndex&) {
    ++visited;
    return visited < 4;
  });
  EXPECT_EQ(visited, 4);
}

TEST(Dda, BlockVariantVisitsTheSameVoxels) {
  const VoxelLattice lat(0.2);
  const VoxelBlockRange block{VoxelIndex(-20, -20, -20), VoxelIndex(40, 41, 42)};
  Rng rng(4);
  for (int n = 0; n < 1000; ++n) {
    const Vec3 from(rng.uniform(-3.9, 3.9), rng.uniform(-3.9, 4.1), rng.uniform(-3.9, 4.3));
    const Vec3 to(rng.uniform(-3.9, 3.9), rng.uniform(-3.9, 4.1), rng.uniform(-3.9, 4.3));
    std::vector<std::int64_t> want;
    for (const VoxelIndex& i : traverse(lat, from, to)) want.push_back(block.linear(i));
    std::vector<std::int64_t> got;
    traverseSegmentInBlock(lat, block, from, to, [&](std::int64_t k) { got.push_back(k); });
    EXPECT_EQ(got, want);
  }
}

}  // namespace
}  // namespace dep
