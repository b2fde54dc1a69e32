#include "hexmesh/smooth/smooth.h"
#include "core/error.h"
#include "core/predicates.h"
#include "core/reference_hex.h"
#include "fixtures.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/dice.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/generate.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/quality/report.h"
#include "surface/remesh.h"
#include "surface/surface.h"
#include "tetmesh/patch_distance.h"
#include "tetmesh/tetrahedralize.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <map>
#include <random>
#include <string>

using namespace tthex;

namespace {

constexpr SmoothMethod kAll[] = {SmoothMethod::iso, SmoothMethod::skew,
                                 SmoothMethod::ar,  SmoothMethod::thesis,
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
      mn = std::min(mn,
                    e0.dot(e1.cross(e2)) / (e0.norm() * e1.norm() * e2.norm()));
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
  EXPECT_THROW(
      smooth(m, {.joint_target = std::numeric_limits<double>::quiet_NaN()}),
      Error);
  EXPECT_THROW(smooth(m, {.curved_slide_angle = -1}), Error);
  EXPECT_THROW(smooth(m, {.curved_slide_angle = 90}), Error);
  EXPECT_THROW(smooth(m, {.curved_slide_deviation = 0}), Error);
  EXPECT_THROW(smooth(m, {.curved_slide_deviation = -1e-3}), Error);
  EXPECT_THROW(smooth(m, {.curved_slide_deviation =
                              std::numeric_limits<double>::infinity()}),
               Error);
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
    smooth(
        m,
        {.method = SmoothMethod::opt, .iterations = 30, .polish_sweeps = 50});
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
    const TriSurface s =
        read_surface(std::string(TTHEX_DATA_DIR) + "/cube.off");
    HexMesh m = dice(tetrahedralize(s));
    m.build_adjacency();
    const double before = min_corner_sj(m);
    const SmoothReport r =
        smooth(m, {.method = SmoothMethod::opt, .sj_keep_worst = keep});
    EXPECT_GT(r.after.mean_scaled_jacobian,
              r.before.mean_scaled_jacobian + 0.1);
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
    const SmoothReport ra = smooth(a, {.method = SmoothMethod::opt,
                                       .polish_sweeps = 100,
                                       .joint_patches = 0});
    const SmoothReport rb = smooth(b, {.method = SmoothMethod::opt,
                                       .polish_sweeps = 100,
                                       .joint_target = 0.4});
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
    if (m.point(NodeId(v)) == Point(0, 0, 0))
      m.set_point(NodeId(v), Point(0.3, 0.3, 0.3));
  const double before = min_corner_sj(m);
  ASSERT_LT(before, 0.25);
  const SmoothReport r = smooth(m, {.method = SmoothMethod::opt,
                                    .boundary_slide = false,
                                    .joint_target = 0.4});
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

// ---- hanging nodes (issue 13)
// ------------------------------------------------

namespace {

// Staggered edges: coarse A = [0,2]x[0,1]x[0,1] with midedge nodes at x = 1,
// coarse B = [1,3]x[-1,0]x[-1,0] with midedge nodes at x = 2, unit cubes
// around them. On the line y = z = 0 their edges overlap by one fine edge,
// so (1,0,0) hangs from (2,0,0) and (2,0,0) from (1,0,0). Conforming, every
// node at its place; the same mesh as tests/data/staggered_edges.tth.
HexMesh staggered_edges() {
  HexMesh m;
  std::map<std::array<int, 3>, NodeId> ids;
  const auto node = [&](int x, int y, int z) {
    auto [it, fresh] = ids.try_emplace({x, y, z}, NodeId());
    if (fresh) it->second = m.add_node(Point(x, y, z));
    return it->second;
  };
  const auto box = [&](int x0, int x1, int y0, int y1, int z0, int z1,
                       int mid) {
    const CellId c =
        m.add_hex({node(x0, y0, z0), node(x1, y0, z0), node(x1, y1, z0),
                   node(x0, y1, z0), node(x0, y0, z1), node(x1, y0, z1),
                   node(x1, y1, z1), node(x0, y1, z1)});
    if (mid < 0) return;
    // the 4 edges along x: 0 (0,1), 2 (2,3), 4 (4,5), 6 (6,7)
    m.set_slot(c, 8 + 0, node(mid, y0, z0));
    m.set_slot(c, 8 + 2, node(mid, y1, z0));
    m.set_slot(c, 8 + 4, node(mid, y0, z1));
    m.set_slot(c, 8 + 6, node(mid, y1, z1));
  };
  box(0, 2, 0, 1, 0, 1, 1);  // A
  box(2, 3, 0, 1, 0, 1, -1);
  box(0, 1, -1, 0, -1, 0, -1);
  box(1, 3, -1, 0, -1, 0, 2);  // B
  for (int x = 0; x < 3; ++x) {
    box(x, x + 1, -1, 0, 0, 1, -1);
    box(x, x + 1, 0, 1, -1, 0, -1);
  }
  m.build_adjacency();
  return m;
}

NodeId node_at(const HexMesh& m, const Point& p) {
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.is_alive(NodeId(v)) && m.point(NodeId(v)) == p) return NodeId(v);
  return NodeId();
}

}  // namespace

// Before: the smoother's roots() recursed between (1,0,0) and (2,0,0) until
// the stack overflowed. Now every user of the hanging-node rule refuses the
// mesh the same way, and smooth() leaves it as it was.
TEST(Smooth, StaggeredEdgesRefusedNotRecursed) {
  HexMesh m = staggered_edges();
  ASSERT_TRUE(check_topology(m).ok());
  const NodeId a = node_at(m, Point(1, 0, 0)), b = node_at(m, Point(2, 0, 0));
  const HangingNodes hn(m);
  ASSERT_TRUE(hn.hangs(a));
  ASSERT_TRUE(hn.hangs(b));
  EXPECT_THROW((void)hn.parents(a), TopologyError);
  EXPECT_THROW((void)hn.parents(b), TopologyError);
  // the other midedge nodes (y = 1 or z = 1, off the shared line) resolve
  const NodeId c = node_at(m, Point(1, 1, 1));
  ASSERT_TRUE(hn.hangs(c));
  EXPECT_EQ(hanging_position(m, hn.parents(c)), m.point(c));
  const HexMesh orig = m;
  for (SmoothMethod meth : kAll) {
    try {
      smooth(m, {.method = meth, .iterations = 2});
      ADD_FAILURE() << to_string(meth) << ": staggered edges accepted";
    } catch (const TopologyError& e) {
      EXPECT_NE(std::string(e.what()).find("staggered"), std::string::npos)
          << e.what();
    }
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      EXPECT_EQ(m.point(NodeId(v)), orig.point(NodeId(v)));
  }
}

// ---- graded meshes keep every corner (issue 16)
// ------------------------------

namespace {

// A coarsened diced CAD solid as a new user makes one: the cross sample
// tetrahedralized finely, diced (5,412 hexes), coarsened at every node in
// one pass as `tthex coarsen --all` does (about 600 transition elements).
HexMesh coarsened_cross() {
  const TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/cross.off");
  HexMesh m = dice(tetrahedralize(s, {.max_volume = 0.0005}));
  Coarsener co(m);
  const std::size_t n = m.num_node_slots();
  for (std::size_t v = 0; v < n; ++v)
    if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  return m;
}

// What the quality report says, from the quality module alone.
struct Reported {
  std::size_t inverted = 0, dp_nonpositive = 0;
  std::size_t corner_nonpositive = 0;  // detj_corner_min <= 0
  std::size_t below_0_2 = 0, cells = 0;
  double min_sj = 0, mean_sj = 0, volume = 0;
};
Reported reported(const HexMesh& m) {
  const std::vector<HexQuality> q = compute_quality(m);
  const QualitySummary s = summarize(m, q);
  Reported r;
  r.inverted = s.inverted;
  r.dp_nonpositive = s.dp_nonpositive;
  r.min_sj = std::numeric_limits<double>::infinity();
  for (const HexQuality& h : q) {
    if (!(h.detj_corner_min > 0)) ++r.corner_nonpositive;
    r.min_sj = std::min(r.min_sj, h.scaled_jacobian);
    r.mean_sj += h.scaled_jacobian;
    r.volume += h.volume;
    if (h.scaled_jacobian < 0.2) ++r.below_0_2;
  }
  r.cells = q.size();
  r.mean_sj /= static_cast<double>(q.size());
  for (const MetricStats& ms : s.metrics) {
    if (ms.name != "scaled_jacobian") continue;
    EXPECT_EQ(ms.min, r.min_sj);
  }
  return r;
}

}  // namespace

// On the unfixed smoother iso and thesis left 15-17 hexes with a folded
// corner (DP <= 0, every Gauss point positive, so "inverted: 0"): a fine hex
// whose hanging-node corner followed its parents was judged at its centroid
// and Gauss points only; and opt took the worst scaled Jacobian from 0.050
// to 0.017 through those hexes, which no node's objective sees.
TEST(Smooth, CoarsenedDicedMeshKeepsEveryCorner) {
  const HexMesh graded = coarsened_cross();
  std::size_t transitions = 0;
  for (std::size_t c = 0; c < graded.num_cell_slots(); ++c)
    if (graded.is_alive(CellId(c)) && graded.is_transition(CellId(c)))
      ++transitions;
  ASSERT_GT(transitions, 200u);
  const Reported before = reported(graded);
  ASSERT_EQ(before.corner_nonpositive, 0u);
  ASSERT_EQ(before.dp_nonpositive, 0u);
  ASSERT_EQ(before.inverted, 0u);
  for (SmoothMethod meth :
       {SmoothMethod::iso, SmoothMethod::thesis, SmoothMethod::opt}) {
    HexMesh m = graded;
    const SmoothReport r =
        smooth(m, {.method = meth, .iterations = 5, .joint_patches = 0});
    const Reported after = reported(m);
    const std::string what(to_string(meth));
    EXPECT_EQ(after.corner_nonpositive, 0u) << what;
    EXPECT_LE(after.dp_nonpositive, before.dp_nonpositive) << what;
    EXPECT_EQ(after.inverted, 0u) << what;
    if (meth == SmoothMethod::opt) {
      EXPECT_GE(after.min_sj, before.min_sj)
          << what;  // the keep-the-worst rule
      EXPECT_GT(r.after.mean_scaled_jacobian, r.before.mean_scaled_jacobian);
    }
    // the smoother's summary is the quality report's
    EXPECT_EQ(r.before.inverted, before.inverted) << what;
    EXPECT_EQ(r.before.dp_nonpositive, before.dp_nonpositive) << what;
    EXPECT_EQ(r.after.inverted, after.inverted) << what;
    EXPECT_EQ(r.after.dp_nonpositive, after.dp_nonpositive) << what;
    EXPECT_EQ(r.after.min_scaled_jacobian, after.min_sj) << what;
    // summed in the same order, so to the bit (the mesh has dead cells)
    EXPECT_EQ(r.after.elements, after.cells) << what;
    EXPECT_EQ(r.after.mean_scaled_jacobian, after.mean_sj) << what;
    EXPECT_EQ(r.after.volume, after.volume) << what;
    EXPECT_EQ(r.after.scaled_jacobian_below_0_2, after.below_0_2) << what;
    EXPECT_NEAR(r.volume_change_rel, 0, 1e-12) << what;
    // every hanging node still at its edge's midpoint / face's centre
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
      if (!m.is_alive(CellId(c)) || !m.is_transition(CellId(c))) continue;
      const auto& q = m.corners(CellId(c));
      for (int sl = 8; sl < 26; ++sl) {
        const NodeId v = m.slot(CellId(c), sl);
        if (!v.is_valid()) continue;
        Point want = Point::Zero();
        const bool edge = sl < 20;
        for (int i = 0; i < (edge ? 2 : 4); ++i)
          want +=
              m.point(q[edge ? ref::kEdge[sl - 8][i] : ref::kFace[sl - 20][i]]);
        want /= edge ? 2 : 4;
        EXPECT_LT((m.point(v) - want).norm(), 1e-12) << what << " hex " << c;
      }
    }
  }
}

// hex_valid_reported() is the report's verdict to the bit, on hexes from
// fine to folded (random corners around a unit cube).
TEST(Smooth, ValidReportedIsTheReportsVerdict) {
  std::mt19937 rng(5);
  std::size_t valid = 0, folded_corner = 0;
  for (double amp : {0.05, 0.2, 0.35, 0.5, 0.8})
    for (int i = 0; i < 4000; ++i) {
      std::uniform_real_distribution<double> u(-amp, amp);
      HexPoints x;
      for (int a = 0; a < 8; ++a) {
        const auto& c = ref::kCornerRst[a];
        x[a] = Point(0.5 * (c[0] + 1) + u(rng), 0.5 * (c[1] + 1) + u(rng),
                     0.5 * (c[2] + 1) + u(rng));
      }
      const HexQuality q = hex_quality(x);
      const bool want = !is_inverted(q) && !is_dp_nonpositive(q);
      ASSERT_EQ(hex_valid_reported(x), want) << "amp " << amp << " #" << i;
      valid += want;
      folded_corner += !is_inverted(q) && is_dp_nonpositive(q);
    }
  EXPECT_GT(valid, 1000u);
  EXPECT_GT(folded_corner, 100u);  // the case the smoother used to miss
}

// ---- active set and bounded polish (issue 14)
// ---------------------------------

// After the full sweeps only the nodes of the poor hexes (and around far
// moves) are swept: fewer node visits than sweeping every node each time,
// for a minimum (after the polish passes) within 0.01 of theirs. It is not
// always as good: the diced cross (876 hexes) ends at 0.2563 against
// 0.2610, the jittered cube of seed 8 at 0.3434 against 0.3504; on the
// joint sample the two are equal (docs/performance.md). Taking the poor
// hexes' neighbours into the set closed most of that gap but kept 99 % of
// the joint's nodes active.
TEST(Smooth, ActiveSetKeepsTheMinimumWithFewerVisits) {
  const TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/cross.off");
  const std::vector<std::pair<HexMesh, double>> meshes = {
      {dice(tetrahedralize(s, {.max_volume = 0.002})), 0.01},
      {diced_cube(5, 0.3, 3), 0.01},
      {diced_cube(5, 0.3, 8), 0.01}};
  for (const auto& [start, slack] : meshes) {
    HexMesh a = start, b = start;
    SmoothOptions full{.method = SmoothMethod::opt, .joint_patches = 0};
    full.active_set = false;
    SmoothOptions active = full;
    active.active_set = true;
    const SmoothReport rf = smooth(a, full);
    const SmoothReport ra = smooth(b, active);
    ASSERT_EQ(rf.sweeps, full.iterations);  // enough work for the set to bite
    EXPECT_LT(ra.sweep_visits, rf.sweep_visits);
    EXPECT_GE(ra.after.min_scaled_jacobian,
              rf.after.min_scaled_jacobian - slack - 1e-12)
        << start.num_cells() << " hexes";
    EXPECT_EQ(ra.after.inverted, 0u);
  }
}

// The active set, the polish passes and the joint polish run colour by colour
// or serially: the result is the same for every thread count.
TEST(Smooth, ActiveSweepsAndPolishMatchSerial) {
  HexMesh a = diced_cube(6, 0.3, 9), b = a;
  smooth(a, {.method = SmoothMethod::opt, .threads = 1, .joint_target = 0.4});
  smooth(b, {.method = SmoothMethod::opt, .threads = 4, .joint_target = 0.4});
  for (std::size_t v = 0; v < a.num_node_slots(); ++v)
    ASSERT_EQ(a.point(NodeId(v)), b.point(NodeId(v)));
}

// The joint polish's budget is work, not time: with a target every hex is
// under, it stops when it has spent the sweeps' work (one step over at
// most) and tries at most kPatchesPerBad (64) patches per poor hex.
TEST(Smooth, JointPolishBudgetBoundsItsWork) {
  HexMesh m = diced_cube(5, 0.3, 4);
  const SmoothReport r = smooth(m, {.method = SmoothMethod::opt,
                                    .iterations = 1,
                                    .polish_sweeps = 0,
                                    .joint_target = 0.99});
  ASSERT_GT(r.joint_bad, m.num_cells() / 2);
  EXPECT_TRUE(r.joint_budget_hit);
  // one ascent step evaluates a patch (<= ~60 hexes) a dozen times
  EXPECT_LE(r.joint_work, r.sweep_work + 5000);
  EXPECT_GE(r.joint_work, r.sweep_work);
  EXPECT_LE(r.joint_patches, 64 * r.joint_bad);
  EXPECT_EQ(r.after.inverted, 0u);
  // and a budget of a few patches per poor hex: one poor hex, few patches
  HexMesh g = box_mesh(3, 3, 3, 3, 3, 3);
  for (std::size_t v = 0; v < g.num_node_slots(); ++v)
    if (g.point(NodeId(v)) == Point(1, 1, 1))
      g.set_point(NodeId(v), Point(1.8, 1.8, 1.8));
  const SmoothReport rg = smooth(g, {.method = SmoothMethod::opt,
                                     .iterations = 1,
                                     .polish_sweeps = 0,
                                     .joint_target = 0.99});
  EXPECT_LE(rg.joint_patches, 64 * rg.joint_bad);
  EXPECT_LT(rg.joint_bad, g.num_cells());
}

// A box sheared so that two of its faces meet at atan(1/4): at its fixed
// corners two edges lie on fixed directions, so no smoothing lifts those
// hexes above sin(angle) = 1/sqrt(17); the report's surface_cap says so
// and the joint polish skips them instead of spending patches.
TEST(Smooth, SurfaceCapOfAShearedBox) {
  HexMesh m = box_mesh(3, 3, 3, 3, 3, 3);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const Point p = m.point(NodeId(v));
    m.set_point(NodeId(v), Point(p.x() + 4 * p.y(), p.y(), p.z()));
  }
  const SmoothReport r =
      smooth(m, {.method = SmoothMethod::opt, .joint_target = 0.3});
  EXPECT_NEAR(r.surface_cap, 1 / std::sqrt(17.0), 1e-9);
  EXPECT_GE(r.joint_capped, 1u);
  EXPECT_LE(r.after.min_scaled_jacobian, r.surface_cap + 1e-9);
  EXPECT_EQ(r.after.inverted, 0u);
}

namespace {

// The diced joint (curved patches between creases, some of them curved),
// smoothed by the default smoothing.
struct CurvedRun {
  HexMesh before, after;
  SmoothReport r;
};
CurvedRun smooth_joint(double angle, unsigned threads) {
  const TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/joint.off");
  CurvedRun c;
  c.before = dice(tetrahedralize(s, {.radius_edge = 2}));  // 7,474 tets
  c.after = c.before;
  c.r = smooth(c.after, {.curved_slide_angle = angle, .threads = threads});
  return c;
}

}  // namespace

// With curved_slide_angle the nodes of curved patches and creases slide, each
// staying on the boundary as it was (distance by CGAL's AABB tree to the
// boundary triangles before, not the smoother's own projection); the boundary
// moves by a small fraction of the diagonal, no feature edge is lost, and the
// worst and mean corner rise above what the fixed nodes allow.
TEST(Smooth, CurvedSlideStaysOnTheBoundaryAsItWas) {
  const CurvedRun fixed = smooth_joint(0, 2), slid = smooth_joint(20, 2);
  EXPECT_EQ(fixed.r.surface_nodes + fixed.r.curve_nodes, 0u);
  EXPECT_GT(slid.r.surface_nodes, 1000u);
  EXPECT_GT(slid.r.curve_nodes, 100u);  // the two rims
  EXPECT_EQ(slid.r.after.inverted, 0u);
  const TriSurface b0 = boundary_triangles(fixed.before);
  const PatchDistance dist(b0);
  const double diag = bbox_diagonal(b0);
  double worst = 0;
  std::size_t moved = 0;
  const HexMesh& m = slid.after;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const NodeId id(v);
    const Point &p = slid.before.point(id), &q = m.point(id);
    if (!(dist(p) < 1e-12 * diag)) continue;  // not a boundary node
    worst = std::max(worst, dist(q));
    if (q != p) ++moved;
  }
  EXPECT_GT(moved, 1000u);
  EXPECT_LT(worst, 1e-12 * diag);
  const SurfaceFidelity f = compare_surfaces(b0, boundary_triangles(m), 35);
  EXPECT_GT(f.hausdorff_rel, 0);
  // each node within its reach: 2.5e-4 of the diagonal per quad corner
  EXPECT_LT(f.hausdorff_rel, 4 * 2.5e-4) << f.hausdorff_rel;
  EXPECT_LT(std::abs(slid.r.volume_change_rel), 1e-3);
  EXPECT_EQ(f.feature_edges_kept, f.feature_edges);
  // both end at about the joint polish's target (0.25); the mean is what
  // the freed corners buy (0.509 -> 0.565 by the CLI on this mesh)
  EXPECT_GE(slid.r.after.min_scaled_jacobian, 0.24);
  EXPECT_GT(slid.r.after.mean_scaled_jacobian,
            fixed.r.after.mean_scaled_jacobian + 0.02);
  // the same bits on one thread
  const CurvedRun one = smooth_joint(20, 1);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    ASSERT_EQ(one.after.point(NodeId(v)), m.point(NodeId(v)));
}

// ---- LocalSmoother: chosen nodes only ---------------------------------------

namespace {

// Every cell valid by the smoother's own check (the quality report's corner
// hex, the octants of a transition element).
bool all_valid(const HexMesh& m) {
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)) &&
        !(hex_valid_reported(m.cell_points(CellId(c))) &&
          transition_min_detj(m, CellId(c)) > 0))
      return false;
  return true;
}

}  // namespace

// Only the interior nodes given move (a boundary node given stays), the
// worst corner around them rises, and an edit undoes every move exactly.
TEST(LocalSmoother, MovesOnlyTheInteriorNodesGiven) {
  const int n = 4;
  HexMesh m = box_mesh(n, n, n, n, n, n);
  const NodeId inner((2 * 5 + 2) * 5 + 2), corner(0), side(2);  // (2,2,2)
  m.set_point(inner, Point(2.35, 2.3, 1.75));
  const HexMesh before = m;
  const double worst0 = min_corner_sj(m);
  LocalSmoother ls(m);
  m.begin_edit();
  const auto r = ls.smooth({inner, corner, side});
  EXPECT_EQ(r.movable, 1u);
  EXPECT_GT(r.accepted, 0u);
  EXPECT_EQ(r.cells.size(), 8u);  // the inner node's
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (NodeId(v) != inner) {
      EXPECT_EQ(m.point(NodeId(v)), before.point(NodeId(v))) << v;
    }
  EXPECT_GT(min_corner_sj(m), worst0 + 0.2);
  EXPECT_TRUE(all_valid(m));
  m.rollback_edit();
  EXPECT_EQ(m.points(), before.points());
  // again after the rollback: the smoother's state follows the mesh
  EXPECT_GT(ls.smooth({inner}).accepted, 0u);
  EXPECT_GT(min_corner_sj(m), worst0 + 0.2);
}

// On a graded mesh: the corners of a 2x2x2 parent move, the hanging nodes
// that follow them stay exactly at their edges' midpoints and faces'
// centres (the one rule, hanging_position()), no cell becomes invalid, and
// the boundary does not move.
TEST(LocalSmoother, GradedMeshKeepsHangingNodesAtTheirParents) {
  const int n = 6;
  HexMesh m = box_mesh(n, n, n, n, n, n);
  {
    Coarsener co(m, {.repair_margin = 0});
    ASSERT_TRUE(co.coarsen_at(NodeId((3 * 7 + 3) * 7 + 3)).merged);
  }
  // the parent's corners (2 or 4 in each axis) jittered, its hanging nodes
  // re-placed
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<NodeId> nodes;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const Point p = m.point(NodeId(v));
    if (!m.is_alive(NodeId(v)) || on_grid_boundary(p, n)) continue;
    nodes.push_back(NodeId(v));
    if ((p.array() == 2 || p.array() == 4).all())
      m.set_point(NodeId(v), p + Point(u(rng), u(rng), u(rng)));
  }
  const HangingNodes hn(m);
  ASSERT_GT(hn.nodes().size(), 0u);
  for (NodeId h : hn.nodes())
    m.set_point(h, hanging_position(m, hn.parents(h)));
  ASSERT_TRUE(all_valid(m));
  const HexMesh before = m;
  const double worst0 = min_corner_sj(m);
  LocalSmoother ls(m);
  const auto r = ls.smooth(nodes);
  EXPECT_GT(r.accepted, 0u);
  EXPECT_GE(min_corner_sj(m), worst0);
  EXPECT_TRUE(all_valid(m));
  for (NodeId h : hn.nodes())
    EXPECT_EQ(m.point(h), hanging_position(m, hn.parents(h))) << h.idx();
  std::size_t moved_hanging = 0;
  for (NodeId h : hn.nodes()) moved_hanging += m.point(h) != before.point(h);
  EXPECT_GT(moved_hanging, 0u);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (on_grid_boundary(before.point(NodeId(v)), n)) {
      EXPECT_EQ(m.point(NodeId(v)), before.point(NodeId(v))) << v;
    }
}
