#include "hexmesh/fem/verify.h"
#include "core/error.h"
#include "fixtures.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

#include <random>

using namespace tthex;

namespace {

NodeId grid_node(int i, int j, int k, int nx, int ny) {
  return NodeId((k * (ny + 1) + j) * (nx + 1) + i);
}

// The thesis's plate 6 x 10 x 1, coarsened 60 -> 36 (coarsen_test.cpp).
HexMesh thesis_plate() {
  const int nx = 6, ny = 10;
  HexMesh m = box_mesh(nx, ny, 1, nx, ny, 1);
  Coarsener co(m, {.best_pair = false});
  for (int x : {2, 4})
    for (int y = 1; y <= 8; ++y) co.coarsen_at(grid_node(x, y + 1, 1, nx, ny));
  for (int x : {1, 5})
    for (int y = 2; y <= 8; y += 2) co.coarsen_at(grid_node(x, y, 1, nx, ny));
  return m;
}

HexMesh coarsened_block(int n, bool shift, int passes) {
  HexMesh m = box_mesh(n, n, n, n, n, n);
  Coarsener co(m, {.shift = shift});
  for (int pass = 0; pass < passes; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  return m;
}

void expect_pass(const VerifyReport& r, double tol = 1e-9) {
  EXPECT_TRUE(r.heat.run && r.elasticity.run);
  EXPECT_GT(r.heat.free_dofs, 0u);
  EXPECT_LE(r.heat.rel_error, tol);
  EXPECT_LE(r.elasticity.rel_error, tol);
  EXPECT_LE(r.heat.max_gradient_error, 1e3 * tol);
  EXPECT_LE(r.elasticity.max_gradient_error, 1e3 * tol);
}

}  // namespace

TEST(Verify, RegularAndDistortedGrid) {
  HexMesh m = box_mesh(3, 3, 3, 3, 3, 3);
  expect_pass(verify_patch(m));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (int k = 1; k < 3; ++k)
    for (int j = 1; j < 3; ++j)
      for (int i = 1; i < 3; ++i) {
        const NodeId v = grid_node(i, j, k, 3, 3);
        m.set_point(v, m.point(v) + Point(u(rng), u(rng), u(rng)));
      }
  const auto r = verify_patch(m);
  expect_pass(r);
  EXPECT_EQ(r.transition_cells, 0u);
}

TEST(Verify, CoarsenedThesisPlate) {
  HexMesh m = thesis_plate();
  ASSERT_EQ(m.num_cells(), 36u);
  ASSERT_TRUE(check_solver_mesh(m).ok());
  const auto r = verify_patch(m, {.free_z = true});
  EXPECT_GT(r.transition_cells, 0u);
  EXPECT_GT(r.hanging_nodes, 0u);
  expect_pass(r);
  // with every node fixed the test is empty: free_z is what makes it bite
  const auto all = verify_patch(m);
  EXPECT_EQ(all.heat.free_dofs, 0u);
}

TEST(Verify, CoarsenedBlocks) {
  for (bool shift : {true, false}) {
    HexMesh m = coarsened_block(4, shift, 3);
    ASSERT_LT(m.num_cells(), 64u);
    const auto chk = check_solver_mesh(m);
    ASSERT_TRUE(chk.ok()) << chk.problems[0];
    const auto r = verify_patch(m);
    EXPECT_GT(r.transition_cells, 0u);
    expect_pass(r);
    const auto cg =
        verify_patch(m, {.solver = VerifyOptions::Solver::ConjugateGradient});
    expect_pass(cg, 1e-9);
    EXPECT_GT(cg.heat.iterations, 0);
  }
}

TEST(Verify, RefusesBrokenGrading) {
  HexMesh m = coarsened_block(4, true, 1);
  // drop one midedge node from a transition element: its neighbours on the
  // edge (or its finer neighbours) no longer agree
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId id(c);
    if (!m.is_alive(id) || !m.is_transition(id)) continue;
    for (int s = 8; s < 20; ++s)
      if (m.slot(id, s).is_valid()) {
        m.set_slot(id, s, NodeId());
        const auto chk = check_solver_mesh(m);
        EXPECT_FALSE(chk.ok());
        EXPECT_GT(chk.broken_grading, 0u);
        EXPECT_NE(chk.problems[0].find("hex "), std::string::npos);
        EXPECT_THROW(verify_patch(m), TopologyError);
        return;
      }
  }
  FAIL() << "no transition element";
}

TEST(Verify, RefusesInvertedElement) {
  HexMesh m = box_mesh(2, 2, 2, 2, 2, 2);
  m.set_point(grid_node(1, 1, 1, 2, 2), Point(5, 5, 5));
  m.build_adjacency();
  const auto chk = check_solver_mesh(m);
  EXPECT_GT(chk.inverted, 0u);
  EXPECT_THROW(verify_patch(m), TopologyError);
}
