// Repair smoothing after a merge (CoarsenOptions::repair_margin): near
// misses merge after their neighbourhood is smoothed, a failed repair
// leaves the mesh exactly as it was, and repaired meshes keep every
// invariant of coarsening (boundary, volume, validity, the patch test).
#include "core/hex_jacobian.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/coarsen/driver.h"
#include "hexmesh/dice.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/fem/verify.h"
#include "hexmesh/generate.h"
#include "hexmesh/quality/metrics.h"
#include "mesh_test_support.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace tthex;
using tthex::test::mesh_volume;
using tthex::test::same_mesh;

namespace {

// A diced jittered cube of Kuhn tets (a TTH mesh, as tthex mesh makes).
HexMesh diced(int n, double jitter, unsigned seed) {
  HexMesh m = dice(kuhn_tets(n, jitter, seed));
  m.build_adjacency();
  return m;
}

double min_sj(const HexMesh& m) {
  double mn = 1;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)))
      mn = std::min(mn, hex_scaled_jacobian(m.cell_points(CellId(c))));
  return mn;
}

// Every cell valid (the quality report's check and the octants) and every
// hanging node exactly where its elements want it.
void expect_valid_graded(const HexMesh& m) {
  const auto r = check_topology(m);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems[0]);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId id(c);
    if (!m.is_alive(id)) continue;
    EXPECT_TRUE(hex_valid_reported(m.cell_points(id))) << "hex " << c;
    EXPECT_GT(transition_min_detj(m, id), 0) << "hex " << c;
    for (int s = 8; s < 26; ++s)
      if (const NodeId v = m.slot(id, s); v.is_valid()) {
        EXPECT_EQ(m.point(v), slot_position(m, m.corners(id), s))
            << "hex " << c << " slot " << s;
      }
  }
}

const CoarsenOptions kNoRepair{.repair_margin = 0};
const CoarsenOptions kRepair{};

}  // namespace

// A structured 2x2x2 block (around grid node (2, 2, 2)) with its corner
// (3, 3, 3) jittered, under the floor 0.999: refused without repair
// (CoarsenBlock.EightCellsAroundANode), it merges once the interior nodes
// around are smoothed: the jittered corner goes back towards its place,
// and the parent and its neighbours end above the floor.
TEST(CoarsenRepair, JitteredBlockMergesAfterRepair) {
  HexMesh j = box_mesh(6, 6, 6, 6, 6, 6);
  const NodeId jittered((3 * 7 + 3) * 7 + 3), node((2 * 7 + 2) * 7 + 2);
  j.set_point(jittered, Point(3.2, 2.9, 3.1));
  const double vol0 = mesh_volume(j);
  for (const double margin : {0.0, 0.1}) {
    HexMesh m = j;
    Coarsener co(m, {.min_scaled_jacobian = 0.999,
                     .max_cells = 8,
                     .min_cells = 8,
                     .repair_margin = margin});
    const auto at = co.coarsen_at(node);
    EXPECT_EQ(at.merged, margin > 0) << at.rule;
    EXPECT_EQ(at.repaired, margin > 0);
    if (!at.merged) {
      EXPECT_EQ(at.rule, "verification: distorted");
      EXPECT_TRUE(same_mesh(j, m));
      continue;
    }
    EXPECT_EQ(at.n_cells, 8);
    EXPECT_LT((m.point(jittered) - Point(3, 3, 3)).norm(),
              0.5 * (j.point(jittered) - Point(3, 3, 3)).norm());
    EXPECT_GT(at.min_scaled_jacobian, 0.999);
    expect_valid_graded(m);
    EXPECT_NEAR(mesh_volume(m), vol0, 1e-12 * vol0);
    for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
      const Point& x = j.point(NodeId(v));
      if (x.minCoeff() == 0 || x.maxCoeff() == 6) {
        EXPECT_EQ(m.point(NodeId(v)), x) << v;  // the boundary
      }
    }
  }
}

// On the input mesh, node by node: attempts that the coarsener refuses
// without repair (the floor, or a wedge) and merges with it. Each one is
// valid, keeps the floor, the boundary area and the volume; a node
// refused without repair leaves the mesh exactly as it was.
TEST(CoarsenRepair, NearMissesMergeAfterRepair) {
  const HexMesh m0 = diced(3, 0.2, 5);
  const double vol0 = mesh_volume(m0);
  Point lo = m0.point(NodeId(0)), hi = lo;
  for (const Point& x : m0.points()) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  int refused = 0, repaired = 0;
  for (std::size_t v = 0; v < m0.num_node_slots(); ++v) {
    HexMesh a = m0;
    Coarsener ca(a, kNoRepair);
    const double area0 = ca.boundary_area();
    const CoarsenAttempt at = ca.coarsen_at(NodeId(v));
    EXPECT_EQ(at.repairs_tried, 0);
    if (at.merged || at.rule.rfind("verification", 0) != 0) continue;
    ++refused;
    EXPECT_TRUE(same_mesh(a, m0)) << v;
    HexMesh b = m0;
    Coarsener cb(b, kRepair);
    const CoarsenAttempt bt = cb.coarsen_at(NodeId(v));
    if (!bt.merged) {
      EXPECT_TRUE(same_mesh(b, m0)) << v;  // the repair rolled back
      EXPECT_EQ(bt.rule, at.rule) << v;    // and says what refused before
      continue;
    }
    EXPECT_TRUE(bt.repaired) << v;
    EXPECT_GT(bt.repairs_tried, 0) << v;
    ++repaired;
    expect_valid_graded(b);
    EXPECT_GT(bt.min_scaled_jacobian, cb.min_scaled_jacobian()) << v;
    EXPECT_GE(min_sj(b), min_sj(m0)) << v;
    EXPECT_NEAR(cb.boundary_area(), area0, 1e-12 * area0);
    EXPECT_NEAR(mesh_volume(b), vol0, 1e-12 * vol0) << v;
    // the boundary stays on the cube's exact planes (a shift may slide a
    // node in its plane; the repair moves interior nodes only)
    for (std::size_t u = 0; u < m0.num_node_slots(); ++u)
      for (int ax = 0; ax < 3; ++ax) {
        const double x = m0.point(NodeId(u))[ax];
        if (x == lo[ax] || x == hi[ax]) {
          EXPECT_EQ(b.point(NodeId(u))[ax], x) << u;
        }
      }
  }
  std::printf("  refused by verification %d, repaired %d\n", refused, repaired);
  EXPECT_GT(repaired, 0);
}

// A sweep with repairs: every attempt whose repair failed leaves the mesh
// exactly as it was (positions, cells, links, incidence).
TEST(CoarsenRepair, FailedRepairRollsBackExactly) {
  HexMesh m = diced(3, 0.2, 5);
  Coarsener co(m, {.repair_margin = 1});  // every positive near miss
  int failed = 0, repaired = 0;
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
      if (!m.is_alive(NodeId(v))) continue;
      const HexMesh before = m;
      const CoarsenAttempt at = co.coarsen_at(NodeId(v));
      repaired += at.repaired;
      if (at.repairs_tried == 0 || at.merged) continue;
      ++failed;
      EXPECT_TRUE(same_mesh(before, m)) << v << " " << at.rule;
    }
  std::printf("  failed repairs %d, repaired merges %d\n", failed, repaired);
  EXPECT_GT(failed, 0);
  EXPECT_GT(repaired, 0);
  expect_valid_graded(m);
}

// A whole sweep with repairs: more hexes go than without, the mesh keeps
// the floor, its boundary and volume, and passes the patch test (a valid
// graded finite-element mesh).
TEST(CoarsenRepair, RepairedSweepKeepsTheInvariants) {
  const HexMesh m0 = diced(3, 0.2, 5);
  std::vector<NodeId> all;
  for (std::size_t v = 0; v < m0.num_node_slots(); ++v) all.emplace_back(v);
  HexMesh a = m0, b = m0;
  CoarsenRunOptions off, on;
  off.coarsen = kNoRepair;
  off.passes = on.passes = 3;
  const CoarsenRun ra = coarsen_nodes(a, all, off);
  const CoarsenRun rb = coarsen_nodes(b, all, on);
  std::printf(
      "  hexes %zu: %zu without repair, %zu with (%zu of %zu near "
      "misses repaired, %.3f s)\n",
      m0.num_cells(), a.num_cells(), b.num_cells(), rb.repaired,
      rb.repairs_tried, rb.repair_seconds);
  EXPECT_EQ(ra.repairs_tried, 0u);
  EXPECT_GT(rb.repaired, 0u);
  EXPECT_LT(b.num_cells(), a.num_cells());
  EXPECT_EQ(rb.quality_floor, ra.quality_floor);
  EXPECT_GT(min_sj(b), rb.quality_floor);
  EXPECT_NEAR(rb.boundary_area, ra.boundary_area, 1e-12 * ra.boundary_area);
  EXPECT_NEAR(mesh_volume(b), mesh_volume(m0), 1e-12 * mesh_volume(m0));
  expect_valid_graded(b);
  EXPECT_LE(verify_patch(b).worst(), 1e-9);
}
