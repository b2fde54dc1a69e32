#include "core/union_find.h"

#include <gtest/gtest.h>

using namespace tthex;

TEST(UnionFind, UnitesSetsAndKeepsTheSmallestIdAsRoot) {
  UnionFind u(6);
  for (std::uint32_t i = 0; i < 6; ++i) EXPECT_EQ(u.find(i), i);
  u.unite(4, 2);
  u.unite(5, 4);
  EXPECT_EQ(u.find(5), 2u);
  EXPECT_EQ(u.find(4), 2u);
  u.unite(3, 1);
  u.unite(2, 3);  // {1, 2, 3, 4, 5}: root 1 whichever argument comes first
  for (std::uint32_t i : {1u, 2u, 3u, 4u, 5u}) EXPECT_EQ(u.find(i), 1u) << i;
  EXPECT_EQ(u.find(0), 0u);
  u.unite(1, 1);  // a set with itself: nothing changes
  EXPECT_EQ(u.find(0), 0u);
  EXPECT_EQ(u.find(5), 1u);
}
