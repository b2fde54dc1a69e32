#include "hexmesh/coarsen/coarsen.h"
#include "core/error.h"
#include "core/region.h"
#include "fixtures.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/dice.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/generate.h"
#include "hexmesh/quality/metrics.h"
#include "mesh_test_support.h"
#include "surface/boundary_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

using namespace tthex;
using tthex::test::mesh_volume;
using tthex::test::same_mesh;

namespace {

NodeId grid_node(int i, int j, int k, int nx, int ny) {
  return NodeId((k * (ny + 1) + j) * (nx + 1) + i);
}

// Invariants that every coarsened mesh keeps.
void expect_invariants(const HexMesh& m0, HexMesh& m, double area0,
                       const Coarsener& co, bool shifted) {
  (void)m0;
  const auto r = check_topology(m);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
  EXPECT_NEAR(co.boundary_area(), area0, 1e-12 * area0);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId id(c);
    if (!m.is_alive(id)) continue;
    EXPECT_GT(transition_min_detj(m, id), 0) << "hex " << c;
    EXPECT_GT(min_detj_centroid_gauss(m.cell_points(id)), 0) << "hex " << c;
    if (!shifted || !m.is_transition(id)) continue;
    // hanging nodes at their edge's midpoint / face's centre
    for (int e = 0; e < 12; ++e) {
      const NodeId v = m.slot(id, 8 + e);
      if (!v.is_valid()) continue;
      const Point mid = 0.5 * (m.point(m.corners(id)[ref::kEdge[e][0]]) +
                               m.point(m.corners(id)[ref::kEdge[e][1]]));
      EXPECT_LT((m.point(v) - mid).norm(), 1e-12)
          << "hex " << c << " edge " << e;
    }
    for (int f = 0; f < 6; ++f) {
      const NodeId v = m.slot(id, 20 + f);
      if (!v.is_valid()) continue;
      Point ctr = Point::Zero();
      for (int k : ref::kFace[f]) ctr += 0.25 * m.point(m.corners(id)[k]);
      EXPECT_LT((m.point(v) - ctr).norm(), 1e-12);
    }
  }
}

// A box grid with its nodes and hexes in a shuffled order, each hex's
// corners rotated about its t axis: the same mesh as box_mesh() in another
// numbering, which changes the order --all meets nodes and pairs in.
HexMesh shuffled_box(int nx, int ny, int nz, unsigned seed) {
  const HexMesh b = box_mesh(nx, ny, nz, nx, ny, nz);
  std::mt19937 rng(seed);
  std::vector<std::size_t> perm(b.num_node_slots());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::size_t> inv(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i) inv[perm[i]] = i;
  HexMesh m;
  for (std::size_t i = 0; i < perm.size(); ++i)
    m.add_node(b.point(NodeId(inv[i])));
  std::vector<std::size_t> cells(b.num_cell_slots());
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = i;
  std::shuffle(cells.begin(), cells.end(), rng);
  for (std::size_t c : cells) {
    const HexCorners& q = b.corners(CellId(c));
    const int rot = std::uniform_int_distribution<int>(0, 3)(rng);
    HexCorners r{};
    for (int k = 0; k < 4; ++k) {
      r[k] = NodeId(perm[q[(k + rot) % 4].idx()]);
      r[4 + k] = NodeId(perm[q[4 + (k + rot) % 4].idx()]);
    }
    m.add_hex(r);
  }
  m.build_adjacency();
  return m;
}

// Coarsens at every node, `passes` times; returns the merges.
int coarsen_all(HexMesh& m, Coarsener& co, int passes) {
  int merged = 0;
  for (int pass = 0; pass < passes; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) merged += co.coarsen_at(NodeId(v)).merged;
  return merged;
}

}  // namespace

// The thesis's plate (its 6.2): 6 x 10 x 1 hexes, 154 nodes; 24 steps take
// 60 hexes to 36 with scaled Jacobian and DP 1 everywhere.
TEST(Coarsen, ThesisPlate) {
  const int nx = 6, ny = 10;
  HexMesh m = box_mesh(nx, ny, 1, nx, ny, 1);
  ASSERT_EQ(m.num_nodes(), 154u);
  const HexMesh m0 = m;
  Coarsener co(m, {.best_pair = false, .max_cells = 2});
  const double area0 = co.boundary_area();
  int merged = 0;
  // round 1: pairs along x in columns 1-2 and 3-4 (node on the top face)
  for (int x : {2, 4})
    for (int y = 1; y <= 8; ++y) {
      const auto at = co.coarsen_at(grid_node(x, y + 1, 1, nx, ny));
      EXPECT_TRUE(at.merged) << "x " << x << " y " << y << ": " << at.rule;
      merged += at.merged;
    }
  // round 2: parents along y
  for (int x : {1, 5})
    for (int y = 2; y <= 8; y += 2) {
      const auto at = co.coarsen_at(grid_node(x, y, 1, nx, ny));
      EXPECT_TRUE(at.merged) << "x " << x << " y " << y << ": " << at.rule;
      merged += at.merged;
    }
  EXPECT_EQ(merged, 24);
  EXPECT_EQ(m.num_cells(), 36u);
  expect_invariants(m0, m, area0, co, true);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    const HexQuality q = hex_quality(m.cell_points(CellId(c)));
    EXPECT_NEAR(q.scaled_jacobian, 1.0, 1e-12);
    EXPECT_NEAR(q.dp, 1.0, 1e-12);
  }
  EXPECT_NEAR(mesh_volume(m), 60.0, 1e-12);
  // nodes on the plate's rim are refused by the edge check
  for (int y = 0; y <= ny; ++y) {
    const auto at = co.coarsen_at(grid_node(0, y, 1, nx, ny));
    EXPECT_FALSE(at.merged);
    EXPECT_NE(at.rule.find("edge-check"), std::string::npos) << at.rule;
  }
  EXPECT_EQ(m.num_cells(), 36u);
}

TEST(Coarsen, RefusedAttemptRestoresTheMeshExactly) {
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  // a bump that makes merges around the centre invert a neighbour
  Coarsener co(m);
  const HexMesh before = m;
  // a corner node of the block: edge check
  const auto at = co.coarsen_at(NodeId(0));
  EXPECT_FALSE(at.merged);
  EXPECT_EQ(m.points(), before.points());
}

TEST(Coarsen, InteriorBlockAllNodes) {
  for (bool shift : {true, false}) {
    HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
    const HexMesh m0 = m;
    Coarsener co(m, {.shift = shift, .max_cells = 2});
    const double area0 = co.boundary_area();
    int merged = 0;
    for (int pass = 0; pass < 3; ++pass)
      for (std::size_t v = 0; v < m.num_node_slots(); ++v)
        if (m.is_alive(NodeId(v))) merged += co.coarsen_at(NodeId(v)).merged;
    EXPECT_GT(merged, 0);
    EXPECT_EQ(m.num_cells(), 64u - merged);
    expect_invariants(m0, m, area0, co, shift);
    EXPECT_NEAR(mesh_volume(m), 64.0, 1e-9);
  }
}

// A long box coarsened everywhere made 2-way graded faces with a third
// midedge node (non-conforming) before the pattern check; check_topology
// reports such faces.
TEST(Coarsen, LongBoxGradedFacesStayLegal) {
  HexMesh m = box_mesh(40, 4, 4, 40, 4, 4);
  const HexMesh m0 = m;
  Coarsener co(m, {.max_cells = 2});
  const double area0 = co.boundary_area();
  int merged = 0;
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) merged += co.coarsen_at(NodeId(v)).merged;
  EXPECT_GT(merged, 200);
  expect_invariants(m0, m, area0, co, true);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    for (int lf = 0; lf < 6; ++lf) {
      if (m.is_alive(CellId(c)) && m.is_master(half_face(CellId(c), lf))) {
        EXPECT_TRUE(m.legal_master_pattern(CellId(c), lf));
      }
    }
}

// The best pair is the best of the legal pairs: each pair around a node is
// merged alone (the others filtered out) on a copy of the mesh, and the best
// pair's worst quality must be the highest of theirs. On a mesh coarsened
// once already, where moves cascade through older parents' hanging nodes.
TEST(Coarsen, BestPairIsTheBestLegalPair) {
  // a grid with its interior nodes jittered (pairs of distinct quality),
  // coarsened once at every 13th node (older parents)
  HexMesh m = box_mesh(9, 9, 9, 9, 9, 9);
  {
    std::mt19937 jit(3);
    std::uniform_real_distribution<double> d(-0.15, 0.15);
    for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
      Point x = m.point(NodeId(v));
      if (x.minCoeff() > 0.5 && x.maxCoeff() < 8.5)
        m.set_point(NodeId(v), x + Point(d(jit), d(jit), d(jit)));
    }
    Coarsener co(m, {.max_cells = 2});
    for (std::size_t v = 0; v < m.num_node_slots(); v += 13)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  }
  std::mt19937 rng(17);
  int nodes = 0, merged = 0, contested = 0, refusals_checked = 0;
  for (int t = 0; t < 5000 && merged < 80; ++t) {
    const NodeId v(std::uniform_int_distribution<std::size_t>(
        0, m.num_node_slots() - 1)(rng));
    if (!m.is_alive(v)) continue;
    ++nodes;
    HexMesh c = m;
    Coarsener co(c, {.max_cells = 2});
    const auto r = co.coarsen_at(v);
    // every merge is checked, every other refusal (no pair is legal)
    if (!r.merged && nodes % 2 != 0) continue;
    // the pairs of v's cells that share a face
    std::vector<std::pair<CellId, CellId>> pairs;
    const auto cells = m.cells_of(v);
    for (CellId a : cells)
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId o = m.opposite(half_face(a, lf));
        if (!o.is_valid() || cell_of(o) <= a) continue;
        if (std::find(cells.begin(), cells.end(), cell_of(o)) != cells.end())
          pairs.emplace_back(a, cell_of(o));
      }
    double best = -1;
    int legal = 0;
    for (const auto& [a, b] : pairs) {
      HexMesh c1 = m;
      CoarsenOptions o;
      o.max_cells = 2;
      o.pair_filter = [a, b](CellId x, CellId y) {
        return (x == a && y == b) || (x == b && y == a);
      };
      Coarsener co1(c1, o);
      const auto r1 = co1.coarsen_at(v);
      if (!r1.merged) continue;
      ++legal;
      best = std::max(best, r1.min_scaled_jacobian);
    }
    ASSERT_EQ(r.merged, legal > 0) << "node " << v.idx();
    if (!r.merged) {
      ++refusals_checked;
      continue;
    }
    ++merged;
    contested += legal > 1;
    EXPECT_EQ(r.min_scaled_jacobian, best) << "node " << v.idx();
    m = std::move(c);  // go on from the merged mesh
  }
  std::printf(
      "  %d nodes, %d merged (%d with several legal pairs), %d "
      "refusals checked\n",
      nodes, merged, contested, refusals_checked);
  EXPECT_GE(merged, 80);
  EXPECT_GT(contested, 25);
  EXPECT_GT(refusals_checked, 10);
}

TEST(Coarsen, DicedJitteredMesh) {
  // dice a jittered tet grid, then coarsen at every node
  const TetMesh t = kuhn_tets(3, 0.2, 5);
  HexMesh m = dice(t);
  const double vol0 = mesh_volume(m);
  const HexMesh m0 = m;
  Coarsener co(m);
  const double area0 = co.boundary_area();
  int merged = 0, refused = 0;
  std::map<std::string, int> rules;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    if (!m.is_alive(NodeId(v))) continue;
    const HexMesh before = m;
    const auto at = co.coarsen_at(NodeId(v));
    merged += at.merged;
    refused += !at.merged;
    if (!at.merged) {
      ++rules[at.rule];
      EXPECT_TRUE(same_mesh(before, m))
          << "refusal changed the mesh: " << at.rule;
    }
  }
  EXPECT_GE(rules.size(), 3u);
  for (const auto& [r, n] : rules)
    std::printf("  refused %-28s %d\n", r.c_str(), n);
  EXPECT_GT(merged, 10);
  EXPECT_GT(refused, 10);
  expect_invariants(m0, m, area0, co, true);
  EXPECT_NEAR(mesh_volume(m), vol0, 1e-9 * vol0);
}

// C1: only siblings of one generation merge. In some numberings of the
// plate, --all met a parent of 4 cubes beside one of 2 sharing a full face;
// merging them moved nodes to the middle of a 3-cube edge (scaled Jacobian
// 1 -> 0.894 in shuffles 4 and 7 of bench-style plates). With the rule every
// numbering keeps the plate's perfect shape, and the refusals name it.
TEST(Coarsen, EqualGenerationSiblingsKeepStructuredMeshesPerfect) {
  int generation_refusals = 0;
  struct Case {
    int nx, ny, nz;
  };
  for (const Case& cs : {Case{10, 6, 1}, Case{6, 6, 4}})
    for (unsigned seed = 0; seed < 24; ++seed) {
      HexMesh m = shuffled_box(cs.nx, cs.ny, cs.nz, seed / 2);
      const HexMesh m0 = m;
      // pairs alone, and blocks first (8, 4, then pairs, node by node)
      Coarsener co(m, {.max_cells = seed % 2 ? 8 : 2});
      const double area0 = co.boundary_area();
      int merged = 0;
      for (int pass = 0; pass < 3; ++pass)
        for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
          if (!m.is_alive(NodeId(v))) continue;
          const auto at = co.coarsen_at(NodeId(v));
          merged += at.merged;
          generation_refusals += at.rule == "generation";
        }
      EXPECT_GT(merged, 5) << "seed " << seed;
      EXPECT_GT(m0.num_cells() - m.num_cells(), 10u) << "seed " << seed;
      expect_invariants(m0, m, area0, co, true);
      double worst = 1;
      for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
        if (m.is_alive(CellId(c)))
          worst =
              std::min(worst, hex_scaled_jacobian(m.cell_points(CellId(c))));
      EXPECT_NEAR(worst, 1.0, 1e-12)
          << cs.nx << "x" << cs.ny << "x" << cs.nz << " seed " << seed;
    }
  EXPECT_GT(generation_refusals, 0);
}

// The default quality floor keeps what the mesh had: the worse of 0.2 and
// the mesh's own minimum. With the old 0.05, merges on a jittered grid
// (minimum ~0.5) took the mesh below 0.2.
TEST(Coarsen, DefaultFloorKeepsWhatTheMeshHad) {
  auto jittered = [] {
    HexMesh m = box_mesh(8, 8, 8, 8, 8, 8);
    std::mt19937 jit(5);
    std::uniform_real_distribution<double> d(-0.15, 0.15);
    for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
      const Point x = m.point(NodeId(v));
      if (x.minCoeff() > 0.5 && x.maxCoeff() < 7.5)
        m.set_point(NodeId(v), x + Point(d(jit), d(jit), d(jit)));
    }
    return m;
  };
  auto mesh_min = [](const HexMesh& m) {
    double mn = 1;
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      if (m.is_alive(CellId(c)))
        mn = std::min(mn, hex_scaled_jacobian(m.cell_points(CellId(c))));
    return mn;
  };
  HexMesh m = jittered();
  const double min0 = mesh_min(m);
  ASSERT_GT(min0, 0.2);
  Coarsener co(m);
  EXPECT_EQ(co.min_scaled_jacobian(), 0.2);
  EXPECT_EQ(default_quality_floor(m), 0.2);
  EXPECT_GT(coarsen_all(m, co, 2), 20);
  EXPECT_GT(mesh_min(m), 0.2);
  // a diced mesh, worse than 0.2, keeps its own minimum; with no floor
  // (0) its merges go below it
  const HexMesh diced = dice(kuhn_tets(3, 0.2, 5));
  const double diced0 = mesh_min(diced);
  ASSERT_LT(diced0, 0.2);
  HexMesh d1 = diced;
  Coarsener cod(d1);
  EXPECT_EQ(cod.min_scaled_jacobian(), diced0);
  EXPECT_GT(coarsen_all(d1, cod, 2), 10);
  EXPECT_GE(mesh_min(d1), diced0);
  HexMesh d0 = diced;
  Coarsener co0(d0, {.min_scaled_jacobian = 0});
  EXPECT_EQ(co0.min_scaled_jacobian(), 0);
  coarsen_all(d0, co0, 2);
  EXPECT_LT(mesh_min(d0), diced0);
}

// Coarsening to a goal (driver.h): passes until the goal, the quality floor
// or no progress, and the run says which; kept regions stay fine.
TEST(CoarsenDriver, GoalsAndKeptRegions) {
  auto all_nodes = [](const HexMesh& m) {
    std::vector<NodeId> v;
    for (std::size_t i = 0; i < m.num_node_slots(); ++i)
      if (m.is_alive(NodeId(i))) v.emplace_back(i);
    return v;
  };
  {  // the whole mesh to at most 450 hexes, x < 3 kept fine
    HexMesh m = box_mesh(8, 8, 8, 8, 8, 8);
    CoarsenRunOptions o;
    o.passes = 100;
    o.target_hexes = 450;
    o.keep.push_back(parse_region("box:-1,-1,-1,3,9,9"));
    const CoarsenRun r = coarsen_nodes(m, all_nodes(m), o);
    EXPECT_EQ(r.stopped, "goal");
    // stops at the merge that reaches it (a 2x2x2 block takes 7 hexes)
    EXPECT_LE(m.num_cells(), 450u);
    EXPECT_GT(m.num_cells(), 442u);
    EXPECT_EQ(r.goal_hexes_after, m.num_cells());
    std::size_t fine = 0;
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
      if (!m.is_alive(CellId(c))) continue;
      const HexPoints x = m.cell_points(CellId(c));
      bool in = true;
      for (const Point& p : x) in &= p.x() <= 3;
      if (!in) continue;
      ++fine;
      EXPECT_NEAR(trilinear_volume(x), 1.0, 1e-12) << "kept hex " << c;
    }
    EXPECT_EQ(fine, 3u * 64u);  // every hex of the kept slab
  }
  {  // a region to 70 % of its hexes
    HexMesh m = box_mesh(8, 8, 8, 8, 8, 8);
    CoarsenRunOptions o;
    o.passes = 100;
    o.target_ratio = 0.7;
    o.regions.push_back(parse_region("box:4,-1,-1,9,9,9"));
    const CoarsenRun r = coarsen_nodes(m, nodes_in(m, o.regions[0]), o);
    EXPECT_EQ(r.stopped, "goal");
    EXPECT_EQ(r.goal_hexes_before, 256u);
    EXPECT_LE(r.goal_hexes_after, 179u);
    EXPECT_GT(r.goal_hexes_after, 170u);
    EXPECT_GE(r.passes, 1);
  }
  {  // an unreachable goal on a diced mesh: the floor stops it
    HexMesh m = dice(kuhn_tets(3, 0.2, 5));
    CoarsenRunOptions o;
    o.passes = 100;
    o.target_ratio = 0.1;
    const CoarsenRun r = coarsen_nodes(m, all_nodes(m), o);
    EXPECT_EQ(r.stopped, "quality-floor");
    EXPECT_GT(r.merged, 10u);
    EXPECT_LT(r.passes, 100);
    EXPECT_GT(r.refused_by.at("verification: distorted"), 0u);
  }
  {  // nothing can merge on a 1-hex-thick column: no progress
    HexMesh m = box_mesh(1, 1, 6, 1, 1, 6);
    CoarsenRunOptions o;
    o.passes = 5;
    o.target_hexes = 1;
    const CoarsenRun r = coarsen_nodes(m, all_nodes(m), o);
    EXPECT_EQ(r.stopped, "no-progress");
    EXPECT_EQ(r.merged, 0u);
  }
}

// 8-element coarsening: the 2x2x2 block around an interior node of a box
// becomes one 26-node parent (7 hexes fewer, the centre node gone), exact
// in shape and volume; a block refused by its verification leaves the mesh
// exactly as it was.
TEST(CoarsenBlock, EightCellsAroundANode) {
  HexMesh m = box_mesh(6, 6, 6, 6, 6, 6);
  const HexMesh m0 = m;
  Coarsener co(m);
  const double area0 = co.boundary_area();
  const NodeId v = grid_node(2, 2, 2, 6, 6);
  const auto at = co.coarsen_at(v);
  ASSERT_TRUE(at.merged) << at.rule;
  EXPECT_EQ(at.n_cells, 8);
  EXPECT_EQ(m.num_cells(), 216u - 7u);
  EXPECT_FALSE(m.is_alive(v));
  EXPECT_EQ(m.num_nodes(), 343u - 1u);
  EXPECT_NEAR(at.parent_scaled_jacobian, 1.0, 1e-12);
  int slots = 0;
  for (int s = 8; s < 26; ++s) slots += m.slot(at.a, s).is_valid();
  EXPECT_EQ(slots, 18);  // a 26-node parent: every neighbour is fine
  EXPECT_NEAR(trilinear_volume(m.cell_points(at.a)), 8.0, 1e-12);
  expect_invariants(m0, m, area0, co, true);
  EXPECT_NEAR(mesh_volume(m), 216.0, 1e-9);
  // beside it, the next block shares the parent's face: the 4-way graded
  // face becomes conforming, and its centre (no one's corner now) goes; its
  // midedge nodes stay, corners of the fine hexes around the face's edges
  const auto at2 = co.coarsen_at(grid_node(4, 2, 2, 6, 6));
  ASSERT_TRUE(at2.merged) << at2.rule;
  EXPECT_EQ(at2.n_cells, 8);
  slots = 0;
  for (int s = 8; s < 26; ++s) slots += m.slot(at.a, s).is_valid();
  EXPECT_EQ(slots, 17);
  EXPECT_FALSE(m.is_alive(grid_node(3, 2, 2, 6, 6)));
  EXPECT_TRUE(m.is_alive(grid_node(3, 1, 2, 6, 6)));
  int graded = 0;
  for (int lf = 0; lf < 6; ++lf) graded += m.is_master(half_face(at.a, lf));
  EXPECT_EQ(graded, 5);
  expect_invariants(m0, m, area0, co, true);
  // refused by the floor (a jittered block, SJ floor 0.999, no repair
  // smoothing: with it, CoarsenRepair.JitteredBlock merges): exact rollback
  HexMesh j = box_mesh(6, 6, 6, 6, 6, 6);
  j.set_point(grid_node(3, 3, 3, 6, 6), Point(3.2, 2.9, 3.1));
  Coarsener coj(j, {.min_scaled_jacobian = 0.999,
                    .max_cells = 8,
                    .min_cells = 8,
                    .repair_margin = 0});
  const HexMesh j0 = j;
  const auto r = coj.coarsen_at(grid_node(2, 2, 2, 6, 6));
  EXPECT_FALSE(r.merged);
  EXPECT_EQ(r.rule, "verification: distorted");
  EXPECT_TRUE(same_mesh(j0, j));
}

// 4-element coarsening on the thesis's plate: the 2x2 block of hexes
// around an edge through the plate becomes one parent (3 fewer hexes).
TEST(CoarsenBlock, FourCellsAroundAnEdge) {
  HexMesh m = box_mesh(6, 10, 1, 6, 10, 1);
  const HexMesh m0 = m;
  Coarsener co(m, {.max_cells = 4});
  const double area0 = co.boundary_area();
  const auto at = co.coarsen_at(grid_node(2, 2, 1, 6, 10));
  ASSERT_TRUE(at.merged) << at.rule;
  EXPECT_EQ(at.n_cells, 4);
  EXPECT_EQ(m.num_cells(), 57u);
  EXPECT_NEAR(trilinear_volume(m.cell_points(at.a)), 4.0, 1e-12);
  expect_invariants(m0, m, area0, co, true);
  // the plate with blocks of 4, node by node, keeps scaled Jacobian 1
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  EXPECT_LT(m.num_cells(), 36u);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (m.is_alive(CellId(c))) {
      EXPECT_NEAR(hex_scaled_jacobian(m.cell_points(CellId(c))), 1.0, 1e-12);
    }
  }
  expect_invariants(m0, m, area0, co, true);
  EXPECT_NEAR(mesh_volume(m), 60.0, 1e-9);
}

// A structured box under the driver with blocks of 8 first coarsens by 8
// per merge inside, keeps scaled Jacobian 1, volume and boundary.
TEST(CoarsenBlock, StructuredBoxCoarsensByEight) {
  HexMesh m = box_mesh(8, 8, 8, 8, 8, 8);
  std::vector<NodeId> nodes;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) nodes.emplace_back(v);
  std::map<int, int> by_size;
  CoarsenRunOptions o;
  o.passes = 5;
  o.on_attempt = [&by_size](const CoarsenAttempt& at) {
    if (at.merged) ++by_size[at.n_cells];
  };
  const CoarsenRun r = coarsen_nodes(m, nodes, o);
  EXPECT_GE(by_size[8], 27);  // the 3 x 3 x 3 blocks inside the boundary layer
  std::size_t removed = 0;
  for (const auto& [n, k] : by_size)
    removed += static_cast<std::size_t>((n - 1) * k);
  EXPECT_EQ(m.num_cells(), 512u - removed);
  EXPECT_EQ(r.merged,
            static_cast<std::size_t>(by_size[2] + by_size[4] + by_size[8]));
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (m.is_alive(CellId(c))) {
      EXPECT_NEAR(hex_scaled_jacobian(m.cell_points(CellId(c))), 1.0, 1e-12);
    }
  }
  const auto t = check_topology(m);
  EXPECT_TRUE(t.ok()) << (t.problems.empty() ? "" : t.problems[0]);
  EXPECT_NEAR(mesh_volume(m), 512.0, 1e-9);
}

// Blocks on a diced mesh (a TTH edge node with 4 tets around its edge has
// 8 hexes around it): every refusal restores the mesh exactly, the merged
// mesh keeps the invariants.
TEST(CoarsenBlock, DicedMeshBlocks) {
  HexMesh m = dice(kuhn_tets(4, 0.1, 7));
  const double vol0 = mesh_volume(m);
  const HexMesh m0 = m;
  Coarsener co(m, {.min_scaled_jacobian = 0});
  const double area0 = co.boundary_area();
  std::map<int, int> by_size;
  int refusals_checked = 0;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    if (!m.is_alive(NodeId(v))) continue;
    const bool check = v % 3 == 0;  // a copy per attempt is slow
    HexMesh before;
    if (check) before = m;
    const auto at = co.coarsen_at(NodeId(v));
    if (at.merged) ++by_size[at.n_cells];
    if (!at.merged && check) {
      ++refusals_checked;
      EXPECT_TRUE(same_mesh(before, m))
          << "refusal changed the mesh: " << at.rule;
    }
  }
  for (const auto& [n, k] : by_size)
    std::printf("  %d-cell merges: %d\n", n, k);
  EXPECT_GT(by_size[2], 10);
  EXPECT_GT(by_size[4] + by_size[8], 0);
  EXPECT_GT(refusals_checked, 50);
  expect_invariants(m0, m, area0, co, true);
  EXPECT_NEAR(mesh_volume(m), vol0, 1e-9 * vol0);
}

// ---- one test per refusal rule ----------------------------------------------

namespace {

// The unit cell of a box grid with min corner (i, j, k), found by its centre.
CellId cell_at(const HexMesh& m, int i, int j, int k) {
  const Point want(i + 0.5, j + 0.5, k + 0.5);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    Point x = Point::Zero();
    for (NodeId v : m.corners(CellId(c))) x += m.point(v) / 8;
    if ((x - want).norm() < 0.3) return CellId(c);
  }
  return CellId();
}

// A box grid of unit cubes without the cells at the given min corners.
HexMesh box_without(int n, const std::vector<std::array<int, 3>>& holes) {
  const HexMesh b = box_mesh(n, n, n, n, n, n);
  HexMesh m;
  for (std::size_t v = 0; v < b.num_node_slots(); ++v)
    m.add_node(b.point(NodeId(v)));
  for (std::size_t c = 0; c < b.num_cell_slots(); ++c) {
    const Point x = b.point(b.corners(CellId(c))[0]);
    bool hole = false;
    for (const auto& h : holes) hole |= x == Point(h[0], h[1], h[2]);
    if (!hole) m.add_hex(b.corners(CellId(c)));
  }
  m.build_adjacency();
  return m;
}

// Only the pair {x, y} may merge.
std::function<bool(CellId, CellId)> only(CellId x, CellId y) {
  return [x, y](CellId a, CellId b) {
    return (a == x && b == y) || (a == y && b == x);
  };
}

// One attempt at grid node (i, j, k) of an n^3 box; the refusal must name
// `rule` and leave the mesh exactly as it was.
void expect_refused(HexMesh& m, CoarsenOptions o, int n,
                    std::array<int, 3> node, const std::string& rule) {
  Coarsener co(m, o);
  const HexMesh before = m;
  const auto at = co.coarsen_at(grid_node(node[0], node[1], node[2], n, n));
  EXPECT_FALSE(at.merged) << rule;
  EXPECT_EQ(at.rule.substr(0, rule.size()), rule);
  EXPECT_TRUE(same_mesh(before, m)) << rule;
}

}  // namespace

TEST(CoarsenRule, EdgeCheckTwoOrFewerElements) {
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  expect_refused(m, {}, 4, {0, 0, 0}, "edge-check: 2 or fewer elements");
  expect_refused(m, {}, 4, {2, 0, 0}, "edge-check: 2 or fewer elements");
}

TEST(CoarsenRule, EdgeCheckFreeFaceNormals) {
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  // a bump on the top face: its faces tilt ~35 deg
  m.set_point(grid_node(2, 2, 4, 4, 4), Point(2, 2, 4.7));
  expect_refused(m, {}, 4, {2, 2, 4}, "edge-check: free-face normals differ");
}

TEST(CoarsenRule, ElementEdge) {
  // next to the plate's rim every pair has a hex with two free faces
  HexMesh m = box_mesh(6, 10, 1, 6, 10, 1);
  Coarsener co(m, {.max_cells = 2});
  const auto at = co.coarsen_at(grid_node(1, 1, 1, 6, 10));
  EXPECT_FALSE(at.merged);
  EXPECT_EQ(at.rule, "element-edge");
}

TEST(CoarsenRule, Material) {
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        m.set_material(cell_at(m, i, j, k), (i + j + k) % 2);
  expect_refused(m, {}, 4, {2, 2, 2}, "material");
}

TEST(CoarsenRule, Generation) {
  // p + q merged first (2 cubes); p and r (1 cube) then share r's full x-
  // face, but are of different generations
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  const CellId p = cell_at(m, 1, 1, 1), q = cell_at(m, 2, 1, 1),
               r = cell_at(m, 3, 1, 1);
  Coarsener co(m, {.max_cells = 2, .pair_filter = [&](CellId a, CellId b) {
                     return (a == p && (b == q || b == r)) ||
                            (b == p && (a == q || a == r));
                   }});
  ASSERT_TRUE(co.coarsen_at(grid_node(2, 1, 1, 4, 4)).merged);
  const HexMesh before = m;
  const auto at = co.coarsen_at(grid_node(3, 2, 2, 4, 4));
  EXPECT_FALSE(at.merged);
  EXPECT_EQ(at.rule, "generation");
  EXPECT_TRUE(same_mesh(before, m));
}

TEST(CoarsenRule, FaceMatch) {
  // no pair of the node's hexes may merge (every pair filtered out)
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  expect_refused(m, {.pair_filter = [](CellId, CellId) { return false; }}, 4,
                 {2, 2, 2}, "face-match");
}

TEST(CoarsenRule, BinaryGrading) {
  // two x-pairs end to end: the shared face's perpendicular edges carry
  // midedge nodes (they would end up inside the parent)
  HexMesh m = box_mesh(6, 6, 6, 6, 6, 6);
  const CellId a1 = cell_at(m, 1, 2, 2), a2 = cell_at(m, 2, 2, 2);
  const CellId b1 = cell_at(m, 3, 2, 2), b2 = cell_at(m, 4, 2, 2);
  Coarsener co(m, {.max_cells = 2, .pair_filter = [&](CellId x, CellId y) {
                     auto is = [&](CellId u, CellId v) {
                       return (x == u && y == v) || (x == v && y == u);
                     };
                     return is(a1, a2) || is(b1, b2) || is(a1, b1);
                   }});
  ASSERT_TRUE(co.coarsen_at(grid_node(2, 2, 2, 6, 6)).merged);
  ASSERT_TRUE(co.coarsen_at(grid_node(4, 2, 2, 6, 6)).merged);
  const HexMesh before = m;
  const auto at = co.coarsen_at(grid_node(3, 3, 3, 6, 6));
  EXPECT_FALSE(at.merged);
  EXPECT_EQ(at.rule, "binary-grading");
  EXPECT_TRUE(same_mesh(before, m));
}

TEST(CoarsenRule, BoundaryMismatch) {
  // a step in the top face: one hex of the pair has the boundary above it,
  // the other a hex (the edge check's angle opened, or element-edge wins)
  HexMesh m = box_without(4, {{2, 2, 3}});
  expect_refused(
      m,
      {.edge_angle_deg = 179,
       .max_cells = 2,
       .pair_filter = only(cell_at(m, 1, 2, 2), cell_at(m, 2, 2, 2))},
      4, {2, 2, 2}, "boundary-mismatch");
}

TEST(CoarsenRule, Dimple) {
  // two interior hexes sharing a face whose corner is on the surface (the
  // rim of a hole in the top face)
  HexMesh m = box_without(4, {{2, 2, 3}});
  expect_refused(
      m,
      {.edge_angle_deg = 179,
       .max_cells = 2,
       .pair_filter = only(cell_at(m, 1, 1, 2), cell_at(m, 2, 1, 2))},
      4, {2, 1, 2}, "dimple");
}

TEST(CoarsenRule, BoundaryPlane) {
  // a slight bump on the top face: the shift would move a boundary node
  // whose faces are not exactly coplanar
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  m.set_point(grid_node(2, 2, 4, 4, 4), Point(2, 2, 4.05));
  expect_refused(
      m,
      {.max_cells = 2,
       .pair_filter = only(cell_at(m, 1, 1, 3), cell_at(m, 2, 1, 3))},
      4, {2, 1, 4}, "boundary-plane");
}

TEST(CoarsenRule, VerificationDistorted) {
  // every interior node jittered: no parent around (2, 2, 2) keeps 0.999
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  std::mt19937 jit(1);
  std::uniform_real_distribution<double> d(-0.1, 0.1);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    const Point x = m.point(NodeId(v));
    if (x.minCoeff() > 0.5 && x.maxCoeff() < 3.5)
      m.set_point(NodeId(v), x + Point(d(jit), d(jit), d(jit)));
  }
  expect_refused(m, {.min_scaled_jacobian = 0.999, .repair_margin = 0}, 4,
                 {2, 2, 2}, "verification: distorted");
}

// The rules that need a graded or diced mesh to arise (grading, the wedge
// test, inverted octants): met on --all sweeps of a coarsened long box and
// diced jittered grids; each such refusal leaves the mesh exactly as it was.
TEST(CoarsenRule, GradingWedgeInvertedOnSweeps) {
  std::map<std::string, int> seen;
  auto sweep = [&seen](HexMesh m, CoarsenOptions o) {
    Coarsener co(m, o);
    for (int pass = 0; pass < 2; ++pass)
      for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
        if (!m.is_alive(NodeId(v))) continue;
        const bool check = v % 7 == 0;
        HexMesh before;
        if (check) before = m;
        const auto at = co.coarsen_at(NodeId(v));
        if (at.merged) continue;
        ++seen[at.rule];
        if (check) {
          EXPECT_TRUE(same_mesh(before, m)) << at.rule;
        }
      }
  };
  sweep(box_mesh(40, 4, 4, 40, 4, 4), {.max_cells = 2});
  sweep(dice(kuhn_tets(3, 0.2, 5)), {.min_scaled_jacobian = 0});
  sweep(dice(kuhn_tets(4, 0.25, 9)),
        {.min_scaled_jacobian = 0, .max_cells = 2});
  for (const auto& [r, n] : seen)
    std::printf("  refused %-40s %d\n", r.c_str(), n);
  EXPECT_GT(seen["grading"], 0);
  EXPECT_GT(seen["verification: wedge"], 0);
  EXPECT_GT(seen["edge-check: on an element edge between two free faces"], 0);
  EXPECT_GT(seen["verification: inverted"] + seen["verification: distorted"],
            0);
}
