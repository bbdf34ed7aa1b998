#include <gtest/gtest.h>

#include "dep/core/aabb.h"

namespace dep {
namespace {

TEST(Aabb, DefaultIsEmptyAndExtends) {
  Aabb b;
  EXPECT_TRUE(b.empty());
  EXPECT_DOUBLE_EQ(b.volume(), 0.0);
  b.extend(Vec3(1, 2, 3));
  b.extend(Vec3(-1, 0, 5));
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.min, Vec3(-1, 0, 3));
  EXPECT_EQ(b.max, Vec3(1, 2, 5));
  EXPECT_DOUBLE_EQ(b.volume(), 2.0 * 2.0 * 2.0);
}

TEST(Aabb, DistancesAndIntersection) {
  const Aabb a(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Aabb b(Vec3(2, 0, 0), Vec3(3, 1, 1));
  EXPECT_FALSE(a.intersects(b));
  EXPECT_DOUBLE_EQ(a.distance(b), 1.0);
  EXPECT_DOUBLE_EQ(a.distance(Vec3(0.5, 0.5, 0.5)), 0.0);
  EXPECT_DOUBLE_EQ(a.distance(Vec3(4, 5, 1)), 5.0);
  EXPECT_TRUE(a.intersects(Aabb(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  EXPECT_TRUE(a.intersection(b).empty());
}

}  // namespace
}  // namespace dep
