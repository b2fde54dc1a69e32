#include "hexmesh/fem/solver_io.h"
#include "core/error.h"
#include "fixtures.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/element/shape.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

using namespace tthex;

namespace {

HexMesh coarsened_block() {
  HexMesh m = box_mesh(4, 4, 4, 4, 4, 4);
  Coarsener co(m);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  return m;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(SolverIo, ConstraintsTieEveryHangingNodeToFreeNodes) {
  HexMesh m = coarsened_block();
  const SolverMesh s = make_solver_mesh(m, TransitionExport::Constraints);
  ASSERT_GT(s.transition_cells, 0u);
  EXPECT_EQ(s.hexes.size(), m.num_cells());
  ASSERT_FALSE(s.equations.empty());
  std::set<std::uint32_t> dep;
  for (const auto& eq : s.equations)
    EXPECT_TRUE(dep.insert(eq.dependent).second);
  for (const auto& eq : s.equations) {
    double sum = 0;
    for (const auto& [v, w] : eq.terms) {
      EXPECT_FALSE(dep.count(v)) << "chain not resolved";
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    // the hanging node sits where its equation puts it (straight edges)
    Point p = Point::Zero();
    for (const auto& [v, w] : eq.terms) p += w * s.points[v];
    EXPECT_LT((p - s.points[eq.dependent]).norm(), 1e-12);
  }
  for (std::uint32_t b : s.boundary) EXPECT_FALSE(dep.count(b));
  EXPECT_EQ(s.hanging.size(), s.equations.size());
}

// A hanging node moved off its parents' midpoint (as --no-shift leaves
// them): the constraints export refuses it, naming the node; a move within
// rounding is accepted; the exact export takes the moved node as it is.
TEST(SolverIo, ConstraintsRefuseHangingNodesOffTheirMidpoint) {
  HexMesh m = coarsened_block();
  NodeId h;
  for (std::size_t c = 0; c < m.num_cell_slots() && !h.is_valid(); ++c)
    if (m.is_alive(CellId(c)) && m.is_transition(CellId(c)))
      for (int s = 8; s < 20 && !h.is_valid(); ++s) h = m.slot(CellId(c), s);
  ASSERT_TRUE(h.is_valid());
  const Point at = m.point(h);
  m.set_point(h, at + Point(1e-12, 0, 0));  // rounding: accepted
  EXPECT_NO_THROW(make_solver_mesh(m, TransitionExport::Constraints));
  m.set_point(h, at + Point(0.05, 0.02, 0));
  try {
    make_solver_mesh(m, TransitionExport::Constraints);
    ADD_FAILURE() << "no refusal";
  } catch (const InvalidInput& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("node " + std::to_string(h.idx() + 1)), std::string::npos)
        << w;
    EXPECT_NE(w.find("--transition exact"), std::string::npos) << w;
  }
  EXPECT_NO_THROW(make_solver_mesh(m, TransitionExport::Exact));
}

TEST(SolverIo, ExactSplitsTransitionElementsIntoEightHexes) {
  HexMesh m = coarsened_block();
  const SolverMesh s = make_solver_mesh(m, TransitionExport::Exact);
  const std::size_t plain = m.num_cells() - s.transition_cells;
  EXPECT_EQ(s.hexes.size(), plain + 8 * s.transition_cells);
  for (const auto& eq : s.equations) {
    double sum = 0;
    Point p = Point::Zero();
    for (const auto& [v, w] : eq.terms) {
      sum += w;
      p += w * s.points[v];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_LT((p - s.points[eq.dependent]).norm(), 1e-12);
  }
  // sub-hexes are positive
  for (const auto& h : s.hexes) {
    HexPoints x;
    for (int a = 0; a < 8; ++a) x[a] = s.points[h[a]];
    EXPECT_GT(min_detj_centroid_gauss(x), 0);
  }
}

TEST(SolverIo, WritersProduceTheirFormats) {
  HexMesh m = coarsened_block();
  const std::string dir = ::testing::TempDir();
  write_solver_mesh(m, dir + "t.inp");
  const std::string inp = slurp(dir + "t.inp");
  EXPECT_NE(inp.find("*NODE, NSET=NALL"), std::string::npos);
  EXPECT_NE(inp.find("*ELEMENT, TYPE=C3D8, ELSET=MAT0"), std::string::npos);
  EXPECT_NE(inp.find("*SOLID SECTION, ELSET=MAT0, MATERIAL=MAT0"),
            std::string::npos);
  EXPECT_NE(inp.find("*NSET, NSET=BOUNDARY"), std::string::npos);
  EXPECT_NE(inp.find("*EQUATION\n3\n"), std::string::npos);
  write_solver_mesh(m, dir + "t.k");
  const std::string k = slurp(dir + "t.k");
  EXPECT_EQ(k.rfind("*KEYWORD\n", 0), 0u);
  EXPECT_NE(k.find("*ELEMENT_SOLID"), std::string::npos);
  EXPECT_NE(k.find("*CONSTRAINED_LINEAR_GLOBAL"), std::string::npos);
  EXPECT_NE(k.find("*END"), std::string::npos);
  write_solver_mesh(m, dir + "t.mesh");
  const std::string me = slurp(dir + "t.mesh");
  EXPECT_NE(me.find("Hexahedra\n" + std::to_string(m.num_cells()) + "\n"),
            std::string::npos);
  EXPECT_THROW(write_solver_mesh(m, dir + "t.xyz"), InvalidInput);
}

TEST(SolverIo, WritersRefuseBrokenMeshesNamingElements) {
  HexMesh m = box_mesh(2, 1, 1, 2, 1, 1);
  // a midedge node on the shared edge of one hex only
  const NodeId v = m.add_node(Point(1, 0, 0.5));
  m.set_slot(CellId(0), 8 + 9, v);  // edge (1,5) of hex 1 = x=1, y=0
  m.build_adjacency();
  const std::string out = ::testing::TempDir() + "bad.inp";
  std::remove(out.c_str());
  try {
    write_solver_mesh(m, out);
    FAIL() << "accepted";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("hex 1 and hex 2"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::ifstream(out).good());
  HexMesh inv = box_mesh(1, 1, 1, 1, 1, 1);
  inv.set_point(NodeId(6), Point(-2, -2, -2));
  try {
    write_solver_mesh(inv, out);
    FAIL() << "accepted";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("hex 1: inverted"), std::string::npos)
        << e.what();
  }
}
