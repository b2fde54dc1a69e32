#include "hexmesh/dice.h"
#include "core/error.h"
#include "core/predicates.h"
#include "fixtures.h"
#include "hexmesh/generate.h"
#include "hexmesh/quality/metrics.h"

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

void expect_dicing_invariants(const TetMesh& tm, const DiceOptions& opt = {}) {
  DiceStats st;
  const HexMesh h = dice(tm, opt, &st);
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
    EXPECT_EQ(h.corners(id)[0], tm.tet(TetId(c / 4))[c % 4 == 0   ? 0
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
    // the third tet: numbers count from 1 in file order
    EXPECT_NE(std::string(e.what()).find("tet 3 is inverted"),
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

// A face whose three vertices share a coordinate gets a face node with
// exactly that coordinate (so smoothing can slide it in the plane): with
// (a + b + c) / 3, z = -0.1 came out as -0.10000000000000002.
TEST(Dice, AxisAlignedFaceNodesStayInTheirPlane) {
  TetMesh t;
  for (const Point& p : {Point(-0.1, 0.1, -0.1), Point(0.3, 0.1, -0.1),
                         Point(0.1, 0.7, -0.1), Point(0.1, 0.3, 0.3)})
    t.add_node(p);
  t.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  if (tet_volume(t.point(NodeId(0)), t.point(NodeId(1)), t.point(NodeId(2)),
                 t.point(NodeId(3))) < 0)
    t.set_tet(TetId(0), {NodeId(0), NodeId(2), NodeId(1), NodeId(3)});
  ASSERT_NE((-0.1 + -0.1 + -0.1) / 3.0, -0.1);  // the rounding this avoids
  const HexMesh h = dice(t);
  std::size_t in_plane = 0;
  for (std::size_t v = 0; v < h.num_node_slots(); ++v) {
    const Point& p = h.point(NodeId(v));
    if (p.z() == -0.1) ++in_plane;
  }
  // the face z = -0.1: 3 vertices, 3 edge nodes, 1 face node
  EXPECT_EQ(in_plane, 7u);
}

TEST(Dice, EmptyMesh) {
  const HexMesh h = dice(TetMesh{});
  EXPECT_EQ(h.num_cells(), 0u);
}

// ---- centroid placement (CentroidPlacement::shape) -------------------------

namespace {

TetMesh one_tet(Point a, Point b, Point c, Point d) {
  if (tet_volume(a, b, c, d) < 0) std::swap(c, d);
  TetMesh t;
  for (const Point& p : {a, b, c, d}) t.add_node(p);
  t.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  return t;
}

double min_sj(const HexMesh& h) {
  double m = kVerdictMax;
  for (std::size_t c = 0; c < h.num_cells(); ++c)
    m = std::min(m, hex_scaled_jacobian(h.cell_points(CellId(c))));
  return m;
}

double mean_sj(const HexMesh& h) {
  double s = 0;
  for (std::size_t c = 0; c < h.num_cells(); ++c)
    s += hex_scaled_jacobian(h.cell_points(CellId(c)));
  return s / static_cast<double>(h.num_cells());
}

// Badly shaped tets: needles, caps, slivers, wedges, spindles.
std::vector<std::pair<std::string, TetMesh>> bad_tets() {
  std::vector<std::pair<std::string, TetMesh>> v;
  v.emplace_back("needle",
                 one_tet({0, 0, 0}, {1, 0, 0}, {0.5, 0.8, 0}, {0.5, 0.3, 12}));
  v.emplace_back("needle2",
                 one_tet({0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {3, 2, 1}));
  v.emplace_back(
      "cap", one_tet({0, 0, 0}, {1, 0, 0}, {0.5, 0.9, 0}, {0.5, 0.3, 0.05}));
  v.emplace_back("cap2",
                 one_tet({0, 0, 0}, {4, 0, 0}, {1, 3, 0}, {1.6, 1.1, 0.2}));
  v.emplace_back("sliver",
                 one_tet({0, 0, 0}, {1, 0, 0.05}, {1, 1, 0}, {0, 1, 0.05}));
  v.emplace_back("sliver2",
                 one_tet({0, 0, 0}, {2, 0, 0.2}, {2, 1, 0}, {0, 1, 0.2}));
  v.emplace_back("wedge",
                 one_tet({0, 0, 0}, {0.05, 0.02, 0}, {1, 1, 0}, {0.3, 0.8, 1}));
  v.emplace_back("wedge2",
                 one_tet({0, 0, 0}, {1, 0, 0}, {0.5, 0, 1}, {0.5, 0.15, 0.5}));
  v.emplace_back("spindle",
                 one_tet({0, 0, 0}, {10, 0, 0}, {5, 0.5, 0}, {5, 0, 0.5}));
  return v;
}

// Random tets (vertices in the unit cube), not too flat.
std::vector<std::pair<std::string, TetMesh>> random_tets(int n) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<std::string, TetMesh>> v;
  while (static_cast<int>(v.size()) < n) {
    Point p[4];
    for (Point& q : p) q = Point(u(rng), u(rng), u(rng));
    if (std::abs(tet_volume(p[0], p[1], p[2], p[3])) < 1e-4) continue;
    v.emplace_back("random " + std::to_string(v.size()),
                   one_tet(p[0], p[1], p[2], p[3]));
  }
  return v;
}

void expect_shape_no_worse(const std::string& name, const TetMesh& tm) {
  SCOPED_TRACE(name);
  const HexMesh hv = dice(tm, {.centroid = CentroidPlacement::volume});
  const HexMesh hs = dice(tm, {.centroid = CentroidPlacement::shape});
  ASSERT_EQ(hs.num_cells(), 4u);
  EXPECT_GE(min_sj(hs), min_sj(hv));
  const double vt = tm.total_volume();
  EXPECT_NEAR(hex_volume_sum(hs), vt, 1e-12 * vt);
  for (std::size_t c = 0; c < 4; ++c) {
    const HexPoints x = hs.cell_points(CellId(c));
    EXPECT_GT(min_detj_centroid_gauss(x), 0) << "hex " << c;
    for (int a = 0; a < 8; ++a) {
      const auto& r = ref::kCornerRst[a];
      EXPECT_GT(trilinear_jacobian(x, r[0], r[1], r[2]).determinant(), 0)
          << "hex " << c << " corner " << a;
    }
  }
  // the centroid node (id 14) strictly inside the tet
  const Point t = hs.point(NodeId(14));
  const auto& q = tm.tet(TetId(0));
  for (int k = 0; k < 4; ++k) {
    Point w[4] = {tm.point(q[0]), tm.point(q[1]), tm.point(q[2]),
                  tm.point(q[3])};
    w[k] = t;
    EXPECT_GT(orient3d(w[0], w[1], w[2], w[3]), 0) << "face " << k;
  }
  // deterministic
  const HexMesh again = dice(tm, {.centroid = CentroidPlacement::shape});
  EXPECT_EQ(again.point(NodeId(14)), t);
}

}  // namespace

TEST(DiceCentroid, ShapeNoWorseOnBadTets) {
  for (const auto& [name, tm] : bad_tets()) expect_shape_no_worse(name, tm);
}

TEST(DiceCentroid, ShapeNoWorseOnRandomTets) {
  for (const auto& [name, tm] : random_tets(300))
    expect_shape_no_worse(name, tm);
}

TEST(DiceCentroid, ShapeMovesTheCentroidAndHelps) {
  // not a no-op: on random tets the centroid moves for most and the mean
  // scaled Jacobian of the hexes rises
  int moved = 0;
  double mean_v = 0, mean_s = 0;
  const auto tets = random_tets(200);
  for (const auto& [name, tm] : tets) {
    const HexMesh hv = dice(tm, {.centroid = CentroidPlacement::volume});
    const HexMesh hs = dice(tm, {.centroid = CentroidPlacement::shape});
    moved += hv.point(NodeId(14)) != hs.point(NodeId(14));
    mean_v += mean_sj(hv);
    mean_s += mean_sj(hs);
  }
  EXPECT_GT(moved, static_cast<int>(tets.size()) / 2);
  EXPECT_GT(mean_s, mean_v);
}

TEST(DiceCentroid, RegularTetKeepsTheCentre) {
  const TetMesh tm = one_tet({1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1});
  const HexMesh hs = dice(tm, {.centroid = CentroidPlacement::shape});
  EXPECT_LT(hs.point(NodeId(14)).norm(), 1e-12);
  const HexMesh hv = dice(tm);
  EXPECT_NEAR(min_sj(hs), min_sj(hv), 1e-12);
}

TEST(DiceCentroid, ShapeOnMeshesKeepsTheInvariants) {
  expect_dicing_invariants(test::cube_tets(),
                           {.centroid = CentroidPlacement::shape});
  for (unsigned seed = 1; seed <= 2; ++seed)
    expect_dicing_invariants(jittered_tets(4, 0.3, seed),
                             {.centroid = CentroidPlacement::shape});
}

TEST(DiceCentroid, ParseNames) {
  EXPECT_EQ(parse_centroid_placement("volume"), CentroidPlacement::volume);
  EXPECT_EQ(parse_centroid_placement("shape"), CentroidPlacement::shape);
  EXPECT_STREQ(to_string(CentroidPlacement::shape), "shape");
  try {
    (void)parse_centroid_placement("incentre");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'incentre'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("volume or shape"), std::string::npos);
  }
}
