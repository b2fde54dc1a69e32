#include "core/error.h"
#include "core/predicates.h"
#include "fixtures.h"
#include "hexmesh/dice.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace tthex;

namespace {

// A jittered n^3 grid of cubes, each split into 6 Kuhn tets; materials by x.
TetMesh jittered_tets(int n, double jitter, unsigned seed) {
  return kuhn_tets(n, jitter, seed, true);
}

std::size_t count_unique_edges(const TetMesh& m) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> e;
  for (const auto& t : m.tets())
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        e.insert(std::minmax(t[i].idx(), t[j].idx()));
  return e.size();
}

std::size_t count_unique_faces(const TetMesh& m) {
  std::set<std::array<std::uint32_t, 3>> f;
  for (const auto& t : m.tets())
    for (int k = 0; k < 4; ++k) {
      std::array<std::uint32_t, 3> v;
      int n = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k) v[n++] = t[j].idx();
      std::sort(v.begin(), v.end());
      f.insert(v);
    }
  return f.size();
}

double hex_volume_sum(const HexMesh& h) {
  double s = 0, comp = 0;
  for (std::size_t c = 0; c < h.num_cell_slots(); ++c) {
    const double y = trilinear_volume(h.cell_points(CellId(c))) - comp;
    const double t = s + y;
    comp = (t - s) - y;
    s = t;
  }
  return s;
}

void expect_dicing_invariants(const TetMesh& tm) {
  DiceStats st;
  const HexMesh h = dice(tm, {}, &st);
  EXPECT_EQ(st.edges, count_unique_edges(tm));
  EXPECT_EQ(st.faces, count_unique_faces(tm));
  EXPECT_EQ(h.num_nodes(),
            tm.num_nodes() + st.edges + st.faces + tm.num_tets());
  EXPECT_EQ(h.num_cells(), 4 * tm.num_tets());
  const auto r = check_topology(h);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
  EXPECT_EQ(r.inverted, 0u);
  // every boundary triangle gives 3 boundary quads; every interior
  // triangle 3 interior quad pairs; every tet 6 internal quad pairs.
  const std::size_t tri_faces = st.faces;
  const std::size_t bnd_tris = 2 * tri_faces - 4 * tm.num_tets();
  EXPECT_EQ(r.boundary_faces, 3 * bnd_tris);
  EXPECT_EQ(r.interior_faces, 3 * (tri_faces - bnd_tris) + 6 * tm.num_tets());
  const double vt = tm.total_volume(), vh = hex_volume_sum(h);
  EXPECT_NEAR(vh, vt, 1e-12 * std::abs(vt));
  for (std::size_t c = 0; c < h.num_cell_slots(); ++c) {
    const CellId id(c);
    EXPECT_EQ(h.material(id), tm.material(TetId(c / 4)));
    // corner 0 is the tet vertex
    EXPECT_EQ(h.corners(id)[0], tm.tet(TetId(c / 4))[c % 4 == 0 ? 0
                                  : c % 4 == 1 ? 1
                                  : c % 4 == 2 ? 2
                                               : 3]);
  }
}

}  // namespace

TEST(Dice, SingleRegularTet) {
  TetMesh t;
  t.add_node(Point(1, 1, 1));
  t.add_node(Point(1, -1, -1));
  t.add_node(Point(-1, 1, -1));
  t.add_node(Point(-1, -1, 1));
  TetMesh pos;
  for (const auto& p : t.points()) pos.add_node(p);
  TetCorners c{NodeId(0), NodeId(1), NodeId(2), NodeId(3)};
  if (tet_volume(t.point(c[0]), t.point(c[1]), t.point(c[2]), t.point(c[3])) <
      0)
    std::swap(c[2], c[3]);
  pos.add_tet(c, 7);
  const HexMesh h = dice(pos);
  EXPECT_EQ(h.num_nodes(), 4u + 6u + 4u + 1u);
  EXPECT_EQ(h.num_cells(), 4u);
  // the 4 hexes of a regular tet are congruent: equal volumes
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(trilinear_volume(h.cell_points(CellId(i))),
                pos.total_volume() / 4, 1e-14);
  expect_dicing_invariants(pos);
}

TEST(Dice, CubeOfSixTets) { expect_dicing_invariants(test::cube_tets()); }

TEST(Dice, JitteredGridsWithMaterials) {
  for (unsigned seed = 1; seed <= 3; ++seed)
    expect_dicing_invariants(jittered_tets(4, 0.3, seed));
}

TEST(Dice, HexFacesArePlanarAndHexesConvex) {
  const HexMesh h = dice(jittered_tets(3, 0.3, 9));
  for (std::size_t c = 0; c < h.num_cell_slots(); ++c) {
    const HexPoints x = h.cell_points(CellId(c));
    const double scale = (x[6] - x[0]).norm();
    for (int f = 0; f < 6; ++f) {
      const auto& q = ref::kFace[f];
      const Point n = (x[q[1]] - x[q[0]]).cross(x[q[3]] - x[q[0]]);
      EXPECT_NEAR(n.normalized().dot(x[q[2]] - x[q[0]]), 0.0, 1e-12 * scale);
    }
    // convex: det J > 0 at every corner
    for (int a = 0; a < 8; ++a) {
      const auto& r = ref::kCornerRst[a];
      EXPECT_GT(trilinear_jacobian(x, r[0], r[1], r[2]).determinant(), 0);
    }
  }
}

TEST(Dice, InvertedTetIsRefused) {
  TetMesh t = test::cube_tets();
  auto c = t.tet(TetId(2));
  std::swap(c[0], c[1]);
  t.set_tet(TetId(2), c);
  try {
    dice(t);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("tet 2 is inverted"),
              std::string::npos);
  }
}

TEST(Dice, FlatTetIsRefused) {
  TetMesh t;
  for (int i = 0; i < 4; ++i) t.add_node(Point(i, 2 * i, 0));
  t.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  EXPECT_THROW(dice(t), InvalidInput);
}

TEST(Dice, MissingNodeIsRefused) {
  TetMesh t = test::cube_tets();
  t.set_tet(TetId(0), {NodeId(0), NodeId(1), NodeId(2), NodeId(99)});
  EXPECT_THROW(dice(t), InvalidInput);
}

TEST(Dice, EmptyMesh) {
  const HexMesh h = dice(TetMesh{});
  EXPECT_EQ(h.num_cells(), 0u);
}
