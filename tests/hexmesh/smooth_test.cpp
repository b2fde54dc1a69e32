#include "core/error.h"
#include "core/predicates.h"
#include "core/reference_hex.h"
#include "fixtures.h"
#include "hexmesh/dice.h"
#include "hexmesh/generate.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/smooth/smooth.h"
#include "surface/surface.h"
#include "tetmesh/tetrahedralize.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <string>

using namespace tthex;

namespace {

constexpr SmoothMethod kAll[] = {SmoothMethod::iso, SmoothMethod::skew,
                                 SmoothMethod::ar, SmoothMethod::thesis,
                                 SmoothMethod::opt, SmoothMethod::cond};

std::size_t count_inverted(const HexMesh& m) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)) &&
        !(min_detj_centroid_gauss(m.cell_points(CellId(c))) > 0))
      ++n;
  return n;
}

// Smallest corner scaled Jacobian of the mesh (independent formula: the
// corner's three edges in the reference frame's right-handed order).
double min_corner_sj(const HexMesh& m) {
  static constexpr int kN[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                   {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  double mn = 1;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    const HexPoints x = m.cell_points(CellId(c));
    for (int a = 0; a < 8; ++a) {
      const Point e0 = x[kN[a][0]] - x[a], e1 = x[kN[a][1]] - x[a],
                  e2 = x[kN[a][2]] - x[a];
      mn = std::min(mn, e0.dot(e1.cross(e2)) / (e0.norm() * e1.norm() * e2.norm()));
    }
  }
  return mn;
}

bool on_grid_boundary(const Point& p, int n) {
  for (int a = 0; a < 3; ++a)
    if (p[a] == 0 || p[a] == n) return true;
  return false;
}

// An n^3 grid whose interior nodes are moved at random by up to `amp`
// (valid when amp < 0.5 would not guarantee it; invalid moves are undone).
HexMesh distorted_grid(int n, double amp, unsigned seed, bool allow_inverted) {
  HexMesh m = box_mesh(n, n, n, n, n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amp, amp);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const NodeId id(v);
    const Point p = m.point(id);
    if (on_grid_boundary(p, n)) continue;
    m.set_point(id, p + Point(u(rng), u(rng), u(rng)));
    if (allow_inverted) continue;
    for (CellId c : m.cells_of(id))
      if (!(min_detj_centroid_gauss(m.cell_points(c)) > 0)) {
        m.set_point(id, p);
        break;
      }
  }
  return m;
}

// Jittered cube of Kuhn tets, diced: planar boundary faces on the 6 sides.
HexMesh diced_cube(int n, double jitter, unsigned seed) {
  return dice(kuhn_tets(n, jitter, seed));
}

// Every boundary node is either where it was, or on the same exact
// boundary plane(s) of the axis-aligned box [0,n]^3.
void expect_box_boundary_kept(const HexMesh& before, const HexMesh& after,
                              int n) {
  for (std::size_t v = 0; v < before.num_node_slots(); ++v) {
    const Point& p = before.point(NodeId(v));
    const Point& q = after.point(NodeId(v));
    for (int a = 0; a < 3; ++a) {
      if (p[a] == 0 || p[a] == n) {
        EXPECT_EQ(q[a], p[a]) << "node " << v << " left its boundary plane";
      }
    }
    if (!on_grid_boundary(p, n)) {
      EXPECT_FALSE(on_grid_boundary(q, n) && q != p) << "node " << v;
    }
  }
}

}  // namespace

TEST(Smooth, ParseMethod) {
  for (SmoothMethod m : kAll) EXPECT_EQ(parse_smooth_method(to_string(m)), m);
  EXPECT_THROW(parse_smooth_method("laplace"), Error);
}

TEST(Smooth, RejectsBadOptions) {
  HexMesh m = dice(kuhn_tets(1), {.build_adjacency = false});
  EXPECT_THROW(smooth(m, {.iterations = -1}), Error);
  EXPECT_FALSE(m.has_adjacency());  // refused before anything was built
  m = box_mesh(2, 2, 2, 2, 2, 2);
  EXPECT_THROW(smooth(m, {.iterations = -1}), Error);
  EXPECT_THROW(smooth(m, {.weight = 1.5}), Error);
  EXPECT_THROW(smooth(m, {.joint_target = 1.5}), Error);
  EXPECT_THROW(smooth(m, {.joint_target = -1}), Error);
  EXPECT_THROW(smooth(m, {.joint_target = std::numeric_limits<double>::quiet_NaN()}), Error);
}

TEST(Smooth, PerfectGridStaysValid) {
  for (SmoothMethod meth : kAll) {
    HexMesh m = box_mesh(3, 3, 3, 3, 3, 3);
    const HexMesh orig = m;
    const SmoothReport r = smooth(m, {.method = meth});
    EXPECT_EQ(r.after.inverted, 0u);
    EXPECT_GE(r.after.min_scaled_jacobian, 0.99) << to_string(meth);
    expect_box_boundary_kept(orig, m, 3);
  }
}

// Property test: random distortions, every method, never an inversion, the
// boundary planes kept, the volume unchanged.
TEST(Smooth, RandomDistortedGridsNeverInvert) {
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (SmoothMethod meth : kAll) {
      HexMesh m = distorted_grid(4, 0.45, seed, false);
      ASSERT_EQ(count_inverted(m), 0u);
      const HexMesh orig = m;
      const SmoothReport r =
          smooth(m, {.method = meth, .iterations = 5, .weight = 0.1 * seed});
      EXPECT_EQ(count_inverted(m), 0u) << to_string(meth) << " seed " << seed;
      EXPECT_EQ(r.after.inverted, 0u);
      EXPECT_NEAR(r.volume_change_rel, 0, 1e-12);
      EXPECT_NEAR(r.after.volume, 64.0, 1e-9);
      expect_box_boundary_kept(orig, m, 4);
      if (meth == SmoothMethod::opt) {
        EXPECT_GT(r.after.mean_scaled_jacobian, r.before.mean_scaled_jacobian);
      }
    }
}

// The scaled Jacobian does not see lengths; opt bounds how far an edge at a
// moved node may shrink (0.3 of the node's shortest edge at its first
// visit), so no edge collapses (on femur.off a node once crept towards its
// neighbour until Verdict called the hex degenerate).
double shortest_edge(const HexMesh& m) {
  double mn = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    const HexPoints x = m.cell_points(CellId(c));
    for (int e = 0; e < 12; ++e)
      mn = std::min(mn, (x[ref::kEdge[e][0]] - x[ref::kEdge[e][1]]).norm());
  }
  return mn;
}

TEST(Smooth, OptNeverCollapsesAnEdge) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    HexMesh m = diced_cube(4, 0.35, seed);
    const double before = shortest_edge(m);
    smooth(m, {.method = SmoothMethod::opt, .iterations = 30, .polish_sweeps = 50});
    EXPECT_GE(shortest_edge(m), 0.3 * before * (1 - 1e-12)) << "seed " << seed;
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      EXPECT_LT(hex_scaled_jacobian(m.cell_points(CellId(c))), 1.0 + 1e-12);
  }
}

// opt never makes the worst corner of the mesh worse. On the diced cube.off
// (24 hexes) the plain objective trades 0.408 -> 0.406 at the worst corner
// for a better mean; with the rule the worst corner stays and the mean
// still rises.
TEST(Smooth, OptNeverLowersTheWorstCorner) {
  for (bool keep : {true, false}) {
    const TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/cube.off");
    HexMesh m = dice(tetrahedralize(s));
    m.build_adjacency();
    const double before = min_corner_sj(m);
    const SmoothReport r =
        smooth(m, {.method = SmoothMethod::opt, .sj_keep_worst = keep});
    EXPECT_GT(r.after.mean_scaled_jacobian, r.before.mean_scaled_jacobian + 0.1);
    if (keep)
      EXPECT_GE(min_corner_sj(m), before);
    else  // shows that the rule is what keeps it
      EXPECT_LT(min_corner_sj(m), before);
  }
  for (unsigned seed = 1; seed <= 6; ++seed) {
    HexMesh m = diced_cube(3, 0.3, seed);
    const double before = min_corner_sj(m);
    smooth(m, {.method = SmoothMethod::opt});
    EXPECT_GE(min_corner_sj(m), before) << "seed " << seed;
  }
}

// The joint polish moves all the movable corners of a poor hex together. It
// never lowers the worst corner, keeps the boundary and the edge-length
// rule, and lifts worst corners that node-by-node moves leave where they are.
TEST(Smooth, JointPolishLiftsWhatNodeMovesCannot) {
  int lifted = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    HexMesh a = diced_cube(4, 0.3, seed), b = a;
    const HexMesh orig = a;
    const double edge = shortest_edge(a);
    const SmoothReport ra =
        smooth(a, {.method = SmoothMethod::opt, .polish_sweeps = 100, .joint_patches = 0});
    const SmoothReport rb = smooth(
        b, {.method = SmoothMethod::opt, .polish_sweeps = 100, .joint_target = 0.4});
    EXPECT_EQ(ra.joint_patches, 0u);
    EXPECT_GT(rb.joint_patches, 0u);
    EXPECT_GE(min_corner_sj(b), min_corner_sj(a)) << "seed " << seed;
    if (min_corner_sj(b) > min_corner_sj(a) + 0.02) ++lifted;
    EXPECT_EQ(rb.after.inverted, 0u);
    EXPECT_NEAR(rb.volume_change_rel, 0, 1e-12);
    // the edge rule holds for both (seed 3 without the joint polish once
    // ended at 0.29 times the shortest edge: the rule's reference was a
    // node's shortest edge at its first visit, after a neighbour's move)
    EXPECT_GE(shortest_edge(a), 0.3 * edge * (1 - 1e-12)) << "seed " << seed;
    EXPECT_GE(shortest_edge(b), 0.3 * edge * (1 - 1e-12)) << "seed " << seed;
    expect_box_boundary_kept(orig, b, 4);
  }
  EXPECT_GE(lifted, 6);
}

// A hex whose worst corner and its three edge neighbours are all fixed
// cannot be lifted by any patch: the joint polish skips it (counted as
// locked) instead of spending a patch on it.
TEST(Smooth, JointPolishSkipsLockedHexes) {
  HexMesh m = box_mesh(2, 2, 2, 2, 2, 2);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.point(NodeId(v)) == Point(0, 0, 0)) m.set_point(NodeId(v), Point(0.3, 0.3, 0.3));
  const double before = min_corner_sj(m);
  ASSERT_LT(before, 0.25);
  const SmoothReport r = smooth(
      m, {.method = SmoothMethod::opt, .boundary_slide = false, .joint_target = 0.4});
  EXPECT_GE(r.joint_locked, 1u);
  EXPECT_NEAR(min_corner_sj(m), before, 1e-12);  // nothing can move it
  EXPECT_EQ(r.after.inverted, 0u);
}

TEST(Smooth, DicedCubeEveryMethod) {
  for (SmoothMethod meth : kAll) {
    HexMesh m = diced_cube(3, 0.25, 7);
    const HexMesh orig = m;
    const SmoothReport r = smooth(m, {.method = meth, .iterations = 5});
    EXPECT_EQ(r.before.inverted, 0u);
    EXPECT_EQ(r.after.inverted, 0u) << to_string(meth);
    EXPECT_NEAR(r.volume_change_rel, 0, 1e-12);
    EXPECT_GT(r.plane_nodes, 0u);
    EXPECT_GT(r.line_nodes, 0u);
    EXPECT_EQ(r.fixed_nodes, 8u);  // the cube's corners
    expect_box_boundary_kept(orig, m, 3);
    EXPECT_TRUE(check_topology(m).ok());
  }
}

TEST(Smooth, OptImprovesDicedMesh) {
  HexMesh m = diced_cube(4, 0.3, 3);
  const SmoothReport r = smooth(m, {.method = SmoothMethod::opt});
  EXPECT_GT(r.after.mean_scaled_jacobian, r.before.mean_scaled_jacobian + 0.03);
  EXPECT_GE(r.after.min_scaled_jacobian, r.before.min_scaled_jacobian);
  EXPECT_GT(r.accepted, 0u);
  EXPECT_GE(r.moves_tried, r.accepted + r.reverted);
}

// opt maximises the scaled Jacobian itself (soft-min per hex, barrier below
// 0.35): on diced jittered grids it lifts the worst hex above 0.2 and ends
// with a better minimum and mean than the condition-number smoother.
TEST(Smooth, OptLiftsTheFloorAndBeatsConditionNumber) {
  for (unsigned seed : {3u, 8u, 21u}) {
    HexMesh a = diced_cube(5, 0.3, seed), b = a;
    const SmoothReport ra = smooth(a, {.method = SmoothMethod::opt});
    const SmoothReport rb = smooth(b, {.method = SmoothMethod::cond});
    ASSERT_LT(ra.before.min_scaled_jacobian, 0.2) << "seed " << seed;
    EXPECT_GE(ra.after.min_scaled_jacobian, 0.2) << "seed " << seed;
    EXPECT_GT(ra.after.min_scaled_jacobian, rb.after.min_scaled_jacobian);
    EXPECT_GT(ra.after.mean_scaled_jacobian, rb.after.mean_scaled_jacobian);
    EXPECT_EQ(ra.after.inverted, 0u);
    EXPECT_NEAR(ra.volume_change_rel, 0, 1e-12);
  }
}

// A tilted box: no boundary plane is axis-aligned, so sliding nodes are
// kept only when they are exactly on their plane (exact orient3d).
TEST(Smooth, TiltedBoundaryStaysExactlyOnItsPlanes) {
  HexMesh m = diced_cube(3, 0.2, 11);
  const double c = std::cos(0.3), s = std::sin(0.3);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const Point p = m.point(NodeId(v));
    m.set_point(NodeId(v), Point(c * p.x() - s * p.y(), s * p.x() + c * p.y(),
                                 p.z() + 0.1 * p.x()));
  }
  const HexMesh orig = m;
  const SmoothReport r = smooth(m, {.method = SmoothMethod::opt});
  EXPECT_EQ(r.after.inverted, 0u);
  // every boundary face of the result lies exactly in the plane of the same
  // face before smoothing
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(CellId(ci), lf);
      if (!m.is_boundary(h)) continue;
      const auto f = orig.face_corners(h);
      const Point &a = orig.point(f[0]), &b = orig.point(f[1]),
                  &d = orig.point(f[2]);
      if (collinear(a, b, d)) continue;
      for (NodeId u : f) {
        if (orient3d(a, b, d, orig.point(u)) != 0) continue;  // warped face
        EXPECT_EQ(orient3d(a, b, d, m.point(u)), 0) << "node " << u.idx();
      }
    }
  EXPECT_NEAR(r.volume_change_rel, 0, 1e-12);
}

// Untangling: interior nodes thrown around until elements invert; opt must
// not invert any valid element and here recovers a valid mesh.
TEST(Smooth, OptUntanglesInvertedStarts) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    HexMesh m = distorted_grid(5, 0.9, seed, true);
    const std::size_t inv0 = count_inverted(m);
    ASSERT_GT(inv0, 0u) << "seed " << seed;
    const SmoothReport r =
        smooth(m, {.method = SmoothMethod::opt, .iterations = 30});
    EXPECT_EQ(r.before.inverted, inv0);
    EXPECT_EQ(count_inverted(m), 0u) << "seed " << seed << ": from " << inv0;
    EXPECT_NEAR(r.after.volume, 125.0, 1e-9);
  }
}

// The thesis smoothers must never make a tangled mesh worse.
TEST(Smooth, ThesisMethodsNeverAddInversions) {
  for (SmoothMethod meth : kAll) {
    HexMesh m = distorted_grid(4, 0.8, 5, true);
    const std::size_t inv0 = count_inverted(m);
    smooth(m, {.method = meth, .iterations = 3});
    EXPECT_LE(count_inverted(m), inv0) << to_string(meth);
  }
}

TEST(Smooth, ParallelSweepsMatchSerial) {
  for (SmoothMethod meth : {SmoothMethod::opt, SmoothMethod::iso}) {
    HexMesh a = diced_cube(6, 0.3, 5), b = a;
    smooth(a, {.method = meth, .iterations = 3, .threads = 1});
    smooth(b, {.method = meth, .iterations = 3, .threads = 4});
    for (std::size_t v = 0; v < a.num_node_slots(); ++v)
      ASSERT_EQ(a.point(NodeId(v)), b.point(NodeId(v))) << to_string(meth);
  }
}

TEST(Smooth, NoSlideKeepsEveryBoundaryNode) {
  HexMesh m = diced_cube(3, 0.25, 2);
  const HexMesh orig = m;
  const SmoothReport r =
      smooth(m, {.method = SmoothMethod::opt, .boundary_slide = false});
  EXPECT_EQ(r.plane_nodes + r.line_nodes, 0u);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (on_grid_boundary(orig.point(NodeId(v)), 3)) {
      EXPECT_EQ(m.point(NodeId(v)), orig.point(NodeId(v)));
    }
}

// The bundled samples (small ones; the CLI test and the bench do the rest).
TEST(Smooth, EveryMethodOnSamples) {
  for (const char* name : {"cube.off", "cross.off"}) {
    const TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/" + name);
    const HexMesh diced = dice(tetrahedralize(s));
    for (SmoothMethod meth : kAll) {
      HexMesh m = diced;
      const SmoothReport r = smooth(m, {.method = meth, .iterations = 3});
      EXPECT_EQ(r.after.inverted, 0u) << name << " " << to_string(meth);
      EXPECT_NEAR(r.volume_change_rel, 0, 1e-12) << name;
      if (meth == SmoothMethod::opt) {
        EXPECT_GT(r.after.mean_scaled_jacobian, r.before.mean_scaled_jacobian);
      }
    }
  }
}
