#include "tetmesh/bisect.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/predicates.h"
#include "surface/surface.h"
#include "tetmesh/tetrahedralize.h"

using namespace tthex;

namespace {

TetMesh cube_tets() {
  TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/cube.off");
  require_solid(s, "cube.off");
  return tetrahedralize(s, {.radius_edge = 0});  // few, large tets
}

double max_volume(const TetMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.num_tets(); ++t)
    v = std::max(v, m.volume(TetId(t)));
  return v;
}

// Every face in one or two tets, and the faces in one tet on the cube
// [-1, 1]^3's boundary with a total area of 24: the split stayed conforming
// and left no crack.
void expect_conforming_cube(const TetMesh& m) {
  std::map<std::array<std::uint32_t, 3>, int> faces;
  for (const TetCorners& c : m.tets())
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f;
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != skip) f[k++] = c[i].idx();
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  double area = 0;
  for (const auto& [f, n] : faces) {
    ASSERT_LE(n, 2);
    if (n == 2) continue;
    const Point a = m.point(NodeId(f[0])), b = m.point(NodeId(f[1])),
                c = m.point(NodeId(f[2]));
    bool on_side = false;
    for (int k = 0; k < 3; ++k)
      for (double s : {-1.0, 1.0})
        on_side |= a[k] == s && b[k] == s && c[k] == s;
    EXPECT_TRUE(on_side) << a.transpose() << " / " << b.transpose();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(area, 24.0, 1e-12);
}

}  // namespace

TEST(Bisect, SplitsUntilEveryTetIsUnderTheBound) {
  TetMesh m = cube_tets();
  const std::size_t tets = m.num_tets(), nodes = m.num_nodes();
  const std::vector<Point> before = m.points();
  const double bound = 0.3 * max_volume(m);  // several passes
  const BisectStats st = bisect_oversized(m, {.max_volume = bound});
  EXPECT_TRUE(st.met);
  EXPECT_GT(st.over, 0u);
  EXPECT_GE(st.passes, 2);
  EXPECT_EQ(m.num_tets(), tets + st.added);
  EXPECT_EQ(m.num_nodes(), nodes + st.edges);
  EXPECT_LE(max_volume(m), bound);
  EXPECT_NEAR(m.total_volume(), 8.0, 1e-12);
  for (std::size_t v = 0; v < nodes; ++v)  // old nodes where they were
    EXPECT_EQ(m.point(NodeId(v)), before[v]);
  for (const TetCorners& c : m.tets())
    EXPECT_GT(
        orient3d(m.point(c[0]), m.point(c[1]), m.point(c[2]), m.point(c[3])),
        0);
  expect_conforming_cube(m);
}

TEST(Bisect, KeepsMaterialsAndIsDeterministic) {
  TetMesh a = cube_tets();
  TetMesh m;
  for (const Point& p : a.points()) m.add_node(p);
  for (std::size_t t = 0; t < a.num_tets(); ++t)
    m.add_tet(a.tet(TetId(t)), static_cast<int>(t % 3) + 1);
  TetMesh copy = m;
  const double bound = 0.5 * max_volume(m);
  const BisectStats st = bisect_oversized(m, {.max_volume = bound});
  ASSERT_TRUE(st.met);
  // each material keeps its volume: a tet's halves keep its material
  for (int mat = 1; mat <= 3; ++mat) {
    double v0 = 0, v1 = 0;
    for (std::size_t t = 0; t < copy.num_tets(); ++t)
      if (copy.material(TetId(t)) == mat) v0 += copy.volume(TetId(t));
    for (std::size_t t = 0; t < m.num_tets(); ++t)
      if (m.material(TetId(t)) == mat) v1 += m.volume(TetId(t));
    EXPECT_NEAR(v0, v1, 1e-12) << mat;
  }
  (void)bisect_oversized(copy, {.max_volume = bound});
  EXPECT_EQ(copy.tets(), m.tets());
  EXPECT_EQ(copy.points(), m.points());
}

TEST(Bisect, PassLimitAndBadBound) {
  TetMesh m = cube_tets();
  const std::size_t tets = m.num_tets();
  const BisectStats st = bisect_oversized(
      m, {.max_volume = 1e-3 * max_volume(m), .max_passes = 1});
  EXPECT_FALSE(st.met);
  EXPECT_EQ(st.passes, 1);
  EXPECT_GT(m.num_tets(), tets);
  EXPECT_NEAR(m.total_volume(), 8.0, 1e-12);
  EXPECT_THROW(bisect_oversized(m, {.max_volume = 0}), InvalidInput);
  EXPECT_THROW(bisect_oversized(m, {.max_volume = std::nan("")}), InvalidInput);
  EXPECT_THROW(bisect_oversized(m, {.max_volume = 1, .max_passes = 0}),
               InvalidInput);
  EXPECT_THROW(bisect_oversized(m, {.max_volume = 1, .max_passes = -3}),
               InvalidInput);
}
