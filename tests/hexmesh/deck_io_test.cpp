// Solver decks read back: what tthex export writes (.inp, .k; constraints
// and exact) reads as the graded mesh it came from; a deck that is not
// exactly that, and every malformed tie or parents table, is refused in one
// line; readers say what they read when a file holds nothing they do.
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/coarsen/coarsen.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/fem/verify.h"
#include "hexmesh/generate.h"
#include "hexmesh/io/mesh_io.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include "mesh_test_support.h"

#include <filesystem>
#include <fstream>
#include <regex>

using namespace tthex;
namespace fs = std::filesystem;

namespace {

class DeckIo : public test::TempDirTest {};

// A 6 x 6 x 3 block coarsened everywhere (three passes: chains of hanging
// nodes), two materials, one named; a dead node and a dead cell first, so
// ids have gaps.
HexMesh coarsened_block() {
  HexMesh m = box_mesh(6, 6, 3, 6, 6, 3);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    m.set_material(CellId(c), m.cell_points(CellId(c))[0].y() < 2.5 ? 4 : 0);
  m.material_names()[4] = "STEEL";
  m.build_adjacency();
  Coarsener co(m);
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  return m;
}

using test::transitions;

void expect_refused(const std::string& file, const std::string& pattern) {
  try {
    read_mesh(file);
    ADD_FAILURE() << file << " was read";
  } catch (const InvalidInput& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(file), std::string::npos) << w;
    EXPECT_TRUE(std::regex_search(w, std::regex(pattern)))
        << w << "\n  lacks " << pattern;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
}

std::string replace(std::string t, const std::string& a, const std::string& b) {
  const auto at = t.find(a);
  EXPECT_NE(at, std::string::npos) << a;
  if (at != std::string::npos) t.replace(at, a.size(), b);
  return t;
}

TEST_F(DeckIo, ExportsReadBackAsTheGradedMesh) {
  const HexMesh m = coarsened_block();
  ASSERT_GE(transitions(m), 10u);
  HexMesh mm = m;
  mm.build_adjacency();
  const VerifyReport v0 = verify_patch(mm);
  for (auto mode : {TransitionExport::Constraints, TransitionExport::Exact})
    for (const char* ext : {".inp", ".k"}) {
      const bool exact = mode == TransitionExport::Exact;
      SCOPED_TRACE(std::string(exact ? "exact" : "constraints") + ext);
      const std::string p = path(std::string(exact ? "x" : "c") + ext);
      write_solver_mesh(m, p, {.transition = mode});
      const std::string text = read_file(p);
      EXPECT_EQ(text.find("TTHEX PARENTS") != std::string::npos, exact);
      HexMesh r = read_hex_mesh(p);
      test::expect_same_mesh(m, r, 1e-12);  // as decks print positions
      EXPECT_EQ(transitions(r), transitions(m));
      EXPECT_EQ(r.material_names().at(4), "STEEL");
      r.build_adjacency();
      EXPECT_TRUE(check_topology(r).ok());
      const VerifyReport v1 = verify_patch(r);
      EXPECT_EQ(v1.transition_cells, v0.transition_cells);
      EXPECT_EQ(v1.hanging_nodes, v0.hanging_nodes);
      EXPECT_LT(v1.worst(), 1e-9);
    }
}

TEST_F(DeckIo, PlainDecksAndDecksWithoutTies) {
  // no transition elements: the hexes as they are
  const HexMesh plain = box_mesh(3, 2, 2, 3, 2, 2);
  write_solver_mesh(plain, path("p.inp"));
  write_solver_mesh(plain, path("p.k"));
  for (const char* f : {"p.inp", "p.k"}) {
    const HexMesh r = read_hex_mesh(path(f));
    EXPECT_EQ(r.num_cells(), 12u) << f;
    EXPECT_EQ(r.num_nodes(), plain.num_nodes()) << f;
  }
  // a deck whose ties were left out reads as corners only: non-conforming
  write_solver_mesh(coarsened_block(), path("n.inp"), {.equations = false});
  HexMesh n = read_hex_mesh(path("n.inp"));
  EXPECT_EQ(transitions(n), 0u);
  n.build_adjacency();
  EXPECT_GT(check_topology(n).nonconforming_faces, 0u);
}

TEST_F(DeckIo, BrokenInpDecks) {
  const HexMesh m = coarsened_block();
  write_solver_mesh(m, path("c.inp"));
  write_solver_mesh(m, path("x.inp"), {.transition = TransitionExport::Exact});
  const std::string c = read_file(path("c.inp")), x = read_file(path("x.inp"));
  // the first tie: "*EQUATION\n3\nD, 1, 1., A, 1, -0.5, B, 1, -0.5\n"
  const auto e = c.find("*EQUATION\n3\n");
  ASSERT_NE(e, std::string::npos);
  const std::string first = c.substr(e + 12, c.find('\n', e + 12) - e - 12);
  std::smatch mt;
  ASSERT_TRUE(std::regex_match(
      first, mt,
      std::regex(R"((\d+), 1, 1\., (\d+), 1, -0\.5, (\d+), 1, -0\.5)")))
      << first;
  const std::string dep = mt[1], a = mt[2];
  expect_refused(put("count.inp", replace(c, "*EQUATION\n3\n" + first,
                                          "*EQUATION\n4\n" + first)),
                 "line [0-9]+: \\*EQUATION: 4 terms announced, 3 given");
  expect_refused(put("many.inp", replace(c, "*EQUATION\n3\n" + first,
                                         "*EQUATION\n2\n" + first)),
                 "more than the 2 terms announced");
  expect_refused(put("node.inp", replace(c, first,
                                         "999999, 1, 1., " + a + ", 1, -0.5, " +
                                             std::string(mt[3]) + ", 1, -0.5")),
                 "\\*EQUATION names missing node 999999");
  expect_refused(put("dof.inp", replace(c, first,
                                        dep + ", 7, 1., " + a + ", 7, -0.5, " +
                                            std::string(mt[3]) + ", 7, -0.5")),
                 "dof 7 out of range");
  expect_refused(
      put("mixed.inp", replace(c, first,
                               dep + ", 1, 1., " + a + ", 2, -0.5, " +
                                   std::string(mt[3]) + ", 1, -0.5")),
      "an equation over several dofs");
  expect_refused(
      put("weight.inp", replace(c, first,
                                dep + ", 1, 1., " + a + ", 1, -0.25, " +
                                    std::string(mt[3]) + ", 1, -0.75")),
      "node " + dep + ": its ties differ between dofs");
  {  // the same wrong weights in all three dofs: no longer what export writes
    std::string t = c;
    for (int d = 1; d <= 3; ++d) {
      const std::string s = std::to_string(d);
      t = replace(t,
                  dep + ", " + s + ", 1., " + a + ", " + s + ", -0.5, " +
                      std::string(mt[3]) + ", " + s + ", -0.5",
                  dep + ", " + s + ", 1., " + a + ", " + s + ", -0.25, " +
                      std::string(mt[3]) + ", " + s + ", -0.75");
    }
    expect_refused(put("weights.inp", t),
                   "hangs on no hex edge or face|not what tthex export writes");
  }
  expect_refused(
      put("dofs.inp", replace(c, "*EQUATION\n3\n" + first + "\n", "")),
      "node " + dep + " is not tied in all of dofs 1, 2 and 3");
  expect_refused(put("nonum.inp", replace(c, "*EQUATION\n3\n" + first,
                                          "*EQUATION\n" + first)),
                 "expected the number of terms");
  // exact export: its parents table
  const auto t = x.find("** TTHEX PARENTS ");
  ASSERT_NE(t, std::string::npos);
  const std::string head = x.substr(t, x.find('\n', t) - t);
  const std::string n = head.substr(17);
  expect_refused(put("nopar.inp", replace(x, head, "** a comment")),
                 "TTHEX PARENTS comment is missing");
  expect_refused(
      put("short.inp",
          replace(x, head,
                  "** TTHEX PARENTS " + std::to_string(std::stoi(n) + 1))),
      "TTHEX PARENTS: [0-9]+ ids announced, " + n + " given");
  expect_refused(put("long.inp", replace(x, head,
                                         "** TTHEX PARENTS " +
                                             std::to_string(std::stoi(n) - 1))),
                 "more than the [0-9]+ ids announced");
  expect_refused(
      put("order.inp", replace(x, head + "\n** 1, 2,", head + "\n** 2, 1,")),
      "element 1 names parent 2, 1 expected");
  expect_refused(put("abc.inp", replace(x, head + "\n** 1,", head + "\n** x,")),
                 "expected parent id");
}

TEST_F(DeckIo, BrokenKDecks) {
  const HexMesh m = coarsened_block();
  write_solver_mesh(m, path("c.k"));
  const std::string c = read_file(path("c.k"));
  const auto e = c.find("*CONSTRAINED_LINEAR_GLOBAL\n");
  ASSERT_NE(e, std::string::npos);
  const auto l1 = c.find('\n', e) + 1, l2 = c.find('\n', l1) + 1,
             l3 = c.find('\n', l2) + 1;
  const std::string dep_line = c.substr(l2, l3 - l2);  // "D, 1, 1.0\n"
  const auto next = c.find("\n*", e + 1) + 1;
  expect_refused(
      put("terms.k", replace(c, c.substr(e, next - e),
                             "*CONSTRAINED_LINEAR_GLOBAL\n         1\n")),
      "line [0-9]+: \\*CONSTRAINED_LINEAR_GLOBAL without terms");
  expect_refused(put("lcid.k", replace(c, c.substr(e, l2 - e),
                                       "*CONSTRAINED_LINEAR_GLOBAL\n")),
                 "not tied in all of dofs|without its LCID card|is tied twice");
  expect_refused(put("node.k", replace(c, dep_line, "999999, 1, 1.0\n")),
                 "names missing node 999999");
  expect_refused(put("dof.k", replace(c, dep_line,
                                      dep_line.substr(0, dep_line.find(',')) +
                                          ", 9, 1.0\n")),
                 "dof 9 out of range");
  expect_refused(put("coef.k", replace(c, dep_line,
                                       dep_line.substr(0, dep_line.find(',')) +
                                           ", 1, abc\n")),
                 "expected coefficient|coefficient");
  expect_refused(put("card.k", replace(c, "*NODE\n", "*NODE\n       1\n")),
                 "\\*NODE card needs an id and 3 coordinates");
  expect_refused(put("long.k", replace(c, "*NODE\n", "*NODE %\n")),
                 "\\*NODE % is not supported");
  expect_refused(put("text.k", "garbage\n"),
                 "line 1: data line outside any keyword");
}

TEST_F(DeckIo, ReadersSayWhatTheyRead) {
  // files whose elements are all of kinds the reader skips
  expect_refused(
      put("w.inp",
          "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 0, 1, 0\n4, 0, 0, 1\n5, 1, 0, 1\n"
          "6, 0, 1, 1\n*ELEMENT, TYPE=C3D6\n1, 1, 2, 3, 4, 5, 6\n"),
      "none of its 1 elements is of a kind tthex reads from \\.inp "
      "\\(C3D4/C3D10 tets "
      "and C3D8 hexes");
  expect_refused(
      put("h.mesh",
          "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n0 0 0 0\n1 0 0 0\n"
          "1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n"
          "Hexahedra\n1\n1 2 3 4 5 6 7 8 1\nEnd\n"),
      "none of its 1 elements is of a kind tthex reads from \\.mesh "
      "\\(Tetrahedra\\)");
  // .msh and .vtu of other kinds only (gmsh's 2D mesh: triangles)
  expect_refused(
      put("tri.msh",
          "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n"
          "2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 3\n"
          "$EndElements\n"),
      "none of its 1 elements is of a kind tthex reads from \\.msh \\(4-node "
      "tets and "
      "8-node hexes\\)");
  // a hex deck where tets are expected
  write_solver_mesh(box_mesh(1, 1, 1, 1, 1, 1), path("b.inp"));
  try {
    read_tet_contents(path("b.inp"));
    ADD_FAILURE() << "read as tets";
  } catch (const InvalidInput& e) {
    EXPECT_NE(
        std::string(e.what()).find("holds hexes, a tet mesh was expected"),
        std::string::npos);
  }
  // LS-DYNA tets (node 4 repeated) are tets
  const MeshFile t =
      read_mesh(put("t.k",
                    "*KEYWORD\n*NODE\n1,0,0,0\n2,1,0,0\n3,0,1,0\n4,0,0,1\n"
                    "*ELEMENT_SOLID\n1,1,1,2,3,4,4,4,4,4\n*END\n"));
  ASSERT_TRUE(t.tets);
  EXPECT_EQ(t.tets->num_tets(), 1u);
  EXPECT_NEAR(t.tets->total_volume(), 1.0 / 6, 1e-15);
}

}  // namespace
