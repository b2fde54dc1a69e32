// Graded meshes in .vtu and .msh: the transition elements' slots survive a
// write and a read, a mesh written without them is flagged as
// non-conforming, and every malformed slot table is refused in one line.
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
#include <random>
#include <regex>

using namespace tthex;
namespace fs = std::filesystem;

namespace {

class GradedIo : public test::TempDirTest {};

// A plate coarsened everywhere (the thesis's 6 x 10 x 1 plate and a 6 x 6 x 2
// block), two materials on the block.
HexMesh coarsened(bool block) {
  HexMesh m = block ? box_mesh(6, 6, 2, 6, 6, 2) : box_mesh(6, 10, 1, 6, 10, 1);
  if (block)
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      m.set_material(CellId(c), m.cell_points(CellId(c))[0].x() < 2.5 ? 3 : 0);
  m.material_names()[3] = "steel";
  m.build_adjacency();
  Coarsener co(m);
  for (int pass = 0; pass < 3; ++pass)
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) co.coarsen_at(NodeId(v));
  return m;
}

using test::transitions;

TEST_F(GradedIo, CoarsenedMeshesRoundTripExactly) {
  for (bool block : {false, true}) {
    const HexMesh m = coarsened(block);
    ASSERT_GE(transitions(m), 4u);
    HexMesh mm = m;
    mm.build_adjacency();
    const TopologyReport r0 = check_topology(mm);
    ASSERT_TRUE(r0.ok()) << r0.problems[0];
    ASSERT_GT(r0.graded_faces, 0u);
    const VerifyReport v0 = verify_patch(mm, {.free_z = !block});
    ASSERT_LT(v0.worst(), 1e-9);
    for (const char* ext : {".vtu", ".msh", ".tth"}) {
      SCOPED_TRACE(std::string(block ? "block" : "plate") + ext);
      const std::string p = path(std::string("c") + ext);
      write_hex_mesh(m, p);
      HexMesh r = read_hex_mesh(p);
      test::expect_same_mesh(m, r);
      r.build_adjacency();
      const TopologyReport r1 = check_topology(r);
      EXPECT_TRUE(r1.ok()) << (r1.problems.empty() ? "" : r1.problems[0]);
      EXPECT_EQ(r1.graded_faces, r0.graded_faces);
      EXPECT_EQ(r1.boundary_faces, r0.boundary_faces);
      EXPECT_EQ(r1.interior_faces, r0.interior_faces);
      const VerifyReport v1 = verify_patch(r, {.free_z = !block});
      EXPECT_EQ(v1.transition_cells, v0.transition_cells);
      EXPECT_EQ(v1.hanging_nodes, v0.hanging_nodes);
      EXPECT_EQ(v1.fixed_nodes, v0.fixed_nodes);
      EXPECT_LT(v1.worst(), 1e-9);
    }
  }
}

TEST_F(GradedIo, VtuHasSlotTableAndTransitionFlags) {
  const HexMesh m = coarsened(false);
  write_hex_mesh(m, path("c.vtu"), {.vtu_ascii = true});
  const std::string t = read_file(path("c.vtu"));
  EXPECT_NE(t.find("Name=\"tthex_slots\" NumberOfComponents=\"18\""),
            std::string::npos);
  EXPECT_NE(t.find("Name=\"transition\""), std::string::npos);
  // node_id = the file's 1-based ids: the plate's first node is 1
  const auto at = t.find("Name=\"node_id\" format=\"ascii\">\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(t.substr(t.find('\n', at) + 1, 2), "1\n");
  // a mesh without transition elements writes neither
  write_hex_mesh(box_mesh(2, 2, 2, 1, 1, 1), path("p.vtu"));
  EXPECT_EQ(read_file(path("p.vtu")).find("tthex_slots"), std::string::npos);
  // by default binary as ParaView writes (appended, zlib), the same arrays:
  // it reads back as the ASCII file does, slots included, and is smaller
  write_hex_mesh(m, path("b.vtu"));
  const std::string b = read_file(path("b.vtu"));
  EXPECT_NE(b.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(
      b.find(
          "Name=\"tthex_slots\" NumberOfComponents=\"18\" format=\"appended\""),
      std::string::npos);
  EXPECT_NE(b.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_LT(b.size(), t.size());
  write_tth(read_hex_mesh(path("b.vtu")), path("b.tth"));
  write_tth(read_hex_mesh(path("c.vtu")), path("c.tth"));
  EXPECT_EQ(read_file(path("b.tth")), read_file(path("c.tth")));
}

TEST_F(GradedIo, DroppedTransitionsAreNonConforming) {
  const HexMesh m = coarsened(true);
  for (const char* ext : {".vtu", ".msh"}) {
    SCOPED_TRACE(ext);
    const std::string p = path(std::string("d") + ext);
    write_hex_mesh(m, p, {.cell_fields = {}, .drop_transitions = true});
    HexMesh r = read_hex_mesh(p);
    EXPECT_EQ(transitions(r), 0u);
    r.build_adjacency();
    const TopologyReport tr = check_topology(r);
    EXPECT_FALSE(tr.ok());
    EXPECT_GT(tr.nonconforming_faces, 0u);
    bool named = false;
    for (const auto& s : tr.problems)
      named |= s.rfind("non-conforming (", 0) == 0;
    EXPECT_TRUE(named);
    // the solver check refuses it (export and verify would otherwise give
    // wrong answers without a word)
    EXPECT_FALSE(check_solver_mesh(r).ok());
    EXPECT_THROW(write_solver_mesh(r, path("d.inp")), TopologyError);
    // the graded original has none
    HexMesh g = m;
    g.build_adjacency();
    EXPECT_EQ(find_nonconforming_faces(g).faces, 0u);
  }
}

TEST_F(GradedIo, NonConformingCountsBothSides) {
  // one coarse hex beside 4 finer ones (a 2 x 2 x 1 block of half size),
  // corners only: 1 coarse face + 4 fine faces matched on one side only
  HexMesh m;
  for (int k = 0; k <= 2; ++k)
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 3; ++i) m.add_node(Point(i * 0.5, j * 0.5, k * 0.5));
  auto id = [](int i, int j, int k) { return NodeId((k * 3 + j) * 4 + i); };
  // the coarse hex spans i 0..2, j 0..2, k 0..2; the fine ones i 2..3
  m.add_hex({id(0, 0, 0), id(2, 0, 0), id(2, 2, 0), id(0, 2, 0), id(0, 0, 2),
             id(2, 0, 2), id(2, 2, 2), id(0, 2, 2)});
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      m.add_hex({id(2, j, k), id(3, j, k), id(3, j + 1, k), id(2, j + 1, k),
                 id(2, j, k + 1), id(3, j, k + 1), id(3, j + 1, k + 1),
                 id(2, j + 1, k + 1)});
  // the coarse hex does not use these nodes
  m.build_adjacency();
  const NonConformity nc = find_nonconforming_faces(m);
  EXPECT_EQ(nc.coarse_faces, 1u);
  EXPECT_EQ(nc.faces, 5u);
  EXPECT_NE(nc.first.find("face 1 of hex 1"), std::string::npos) << nc.first;
}

TEST_F(GradedIo, MshRefusesSlotsItCannotExpress) {
  // a midface node without the midedge nodes of its face
  HexMesh m = box_mesh(2, 1, 1, 2, 1, 1);
  const NodeId f = m.add_node(Point(0.5, 0.5, 0));
  m.set_slot(CellId(0), 24, f);
  try {
    write_hex_mesh(m, path("x.msh"));
    ADD_FAILURE() << "written";
  } catch (const InvalidInput& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(".tth"), std::string::npos) << w;
    EXPECT_NE(w.find("tthex export"), std::string::npos) << w;
    EXPECT_NE(w.find("--drop-transitions"), std::string::npos) << w;
  }
  EXPECT_FALSE(fs::exists(path("x.msh")));
  write_hex_mesh(m, path("x.msh"),
                 {.cell_fields = {}, .drop_transitions = true});
  EXPECT_EQ(read_hex_mesh(path("x.msh")).num_cells(), 2u);
  // two hexes on one edge that disagree on its midedge node
  HexMesh e = box_mesh(2, 1, 1, 2, 1, 1);
  const NodeId mid = e.add_node(Point(1, 0, 0.5));
  e.set_slot(CellId(0), 8 + 9,
             mid);  // edge (1,5) of hex 1 is edge (0,4) of hex 2
  EXPECT_THROW(write_hex_mesh(e, path("y.msh")), InvalidInput);
  // .vtu carries any slot set, as .tth does
  write_hex_mesh(m, path("x.vtu"));
  EXPECT_EQ(read_hex_mesh(path("x.vtu")).slot(CellId(0), 24), f);
}

// Truncations and byte flips of graded .vtu and .msh files: an error or a
// mesh, never a crash or another exception.
TEST_F(GradedIo, CorruptedGradedFilesNeverCrash) {
  const HexMesh m = coarsened(true);
  std::mt19937 rng(5);
  for (const char* ext : {".msh", ".vtu", ".ascii.vtu"}) {
    const std::string good = path(std::string("good") + ext);
    write_hex_mesh(m, good, {.vtu_ascii = std::string(ext) == ".ascii.vtu"});
    const std::string text = read_file(good);
    // the graded part is at the end of a .msh: cut and flip there as well
    const std::size_t tail =
        std::string(ext) == ".msh" ? text.rfind("1 1 8 ") : 0;
    ASSERT_NE(tail, std::string::npos);
    const std::string p = path(std::string("bad") + ext);
    int errors = 0;
    for (int i = 0; i < 200; ++i) {
      std::string t = text;
      const std::size_t from = i % 2 ? tail : 0;
      if (i < 80) {
        t.resize(from + rng() % (t.size() - from));
      } else {
        for (int k = 0; k < 2; ++k)
          t[from + rng() % (t.size() - from)] = static_cast<char>(rng() & 0xff);
      }
      std::ofstream(p, std::ios::binary | std::ios::trunc) << t;
      try {
        read_mesh(p);
      } catch (const InvalidInput&) {
        ++errors;
      } catch (const std::exception& e) {
        ADD_FAILURE() << ext << " case " << i << ": " << e.what();
      }
    }
    EXPECT_GE(errors, 80) << ext;  // every truncation is an error
  }
}

// A one-hex .vtu with a slot table row r (18 values) and point data node_id
// 1..9 (or none).
std::string one_hex_vtu(const std::string& row, int components = 18,
                        bool ids = true, int cell_type = 12) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
      "version=\"1.0\">\n"
      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"9\" NumberOfCells=\"1\">\n";
  if (ids)
    s += "<PointData>\n<DataArray type=\"Int64\" Name=\"node_id\" "
         "format=\"ascii\">\n"
         "1 2 3 4 5 6 7 8 9\n</DataArray>\n</PointData>\n";
  s += "<CellData>\n<DataArray type=\"Int64\" Name=\"tthex_slots\" "
       "NumberOfComponents=\"" +
       std::to_string(components) + "\" format=\"ascii\">\n" + row +
       "\n</DataArray>\n</CellData>\n"
       "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n"
       "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1 0.5 0 "
       "0\n</DataArray>\n</Points>\n"
       "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  s += cell_type == 12 ? "0 1 2 3 4 5 6 7" : "0 1 2 4";
  s += "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
       "format=\"ascii\">\n" +
       std::string(cell_type == 12 ? "8" : "4") +
       "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
       "format=\"ascii\">\n" +
       std::to_string(cell_type) +
       "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n"
       "</VTKFile>\n";
  return s;
}

void expect_refused(const std::string& file, const std::string& pattern) {
  try {
    read_hex_mesh(file);
    ADD_FAILURE() << file << " was read";
  } catch (const InvalidInput& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(file), std::string::npos) << w;
    EXPECT_TRUE(std::regex_search(w, std::regex(pattern)))
        << w << " lacks " << pattern;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
}

TEST_F(GradedIo, VtuSlotTableErrors) {
  const std::string zeros17 = "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0";
  // good: slot 8 = node_id 9
  const HexMesh ok = read_hex_mesh(put("ok.vtu", one_hex_vtu("9 " + zeros17)));
  EXPECT_EQ(ok.slot(CellId(0), 8), NodeId(8));
  expect_refused(put("c17.vtu", one_hex_vtu(zeros17, 17)),
                 "17 components, 18 expected");
  expect_refused(put("short.vtu", one_hex_vtu("9 0 0")),
                 "fewer than 18 values|has 3 values");
  expect_refused(put("long.vtu", one_hex_vtu("9 " + zeros17 + " 0")),
                 "more than 18 values");
  expect_refused(put("range.vtu", one_hex_vtu("10 " + zeros17)),
                 "cell 1, slot 8: node_id 10 is no point's node_id");
  expect_refused(put("neg.vtu", one_hex_vtu("-3 " + zeros17)),
                 "node_id -3 out of range");
  expect_refused(put("corner.vtu", one_hex_vtu("0 2 " + zeros17.substr(2))),
                 "slot 9 holds one of the hex's corners");
  expect_refused(put("twice.vtu", one_hex_vtu("9 9 " + zeros17.substr(2))),
                 "slots 8 and 9 hold the same node");
  expect_refused(put("noid.vtu", one_hex_vtu("9 " + zeros17, 18, false)),
                 "node_id, which is missing");
  expect_refused(put("nan.vtu", one_hex_vtu("x " + zeros17)),
                 "expected integer");
  try {
    read_mesh(put("tet.vtu", one_hex_vtu("9 " + zeros17, 18, true, 10)));
    ADD_FAILURE() << "tet with slots read";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("the cell is no hexahedron"),
              std::string::npos)
        << e.what();
  }
}

// A two-hex .msh 4.1 (unit hexes along x, nodes 1-12, node 13 at (1,0,0.5),
// 14 at (1, 0.5, 0.5)) with the given extra element blocks.
std::string two_hex_msh(const std::string& entities, const std::string& blocks,
                        int nblocks, int nextra) {
  std::string s =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n3\n1 1 "
      "\"tthex:midedge\"\n"
      "2 1 \"tthex:midface\"\n3 7 \"steel\"\n$EndPhysicalNames\n$Entities\n" +
      entities + "$EndEntities\n$Nodes\n1 14 1 14\n3 1 0 14\n";
  for (int i = 1; i <= 14; ++i) s += std::to_string(i) + "\n";
  s += "0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 0 1\n1 0 1\n2 0 1\n0 1 "
       "1\n1 1 1\n2 1 1\n"
       "1 0 0.5\n1 0.5 0.5\n$EndNodes\n$Elements\n" +
       std::to_string(1 + nblocks) + " " + std::to_string(2 + nextra) + " 1 " +
       std::to_string(2 + nextra) +
       "\n3 1 5 2\n1 1 2 5 4 7 8 11 10\n2 2 3 6 5 8 9 12 11\n" + blocks +
       "$EndElements\n";
  return s;
}

const std::string kEnt =
    "0 1 1 1\n1 0 0 0 2 1 1 1 1 0\n1 0 0 0 2 1 1 1 1 0\n1 0 0 0 2 1 1 1 7 0\n";

TEST_F(GradedIo, MshGradedElementErrors) {
  // good: edge 2-8 of both hexes carries node 13
  const HexMesh ok = read_hex_mesh(
      put("ok.msh", two_hex_msh(kEnt, "1 1 8 1\n3 2 8 13\n", 1, 1)));
  EXPECT_EQ(ok.slot(CellId(0), 8 + 9), NodeId(12));  // hex 1 edge (1,5)
  EXPECT_EQ(ok.slot(CellId(1), 8 + 8), NodeId(12));  // hex 2 edge (0,4)
  EXPECT_EQ(ok.material(CellId(0)), 7);
  expect_refused(
      put("noedge.msh", two_hex_msh(kEnt, "1 1 8 1\n3 1 3 13\n", 1, 1)),
      "line [0-9]+: midedge line node 1-node 3 is on no hexahedron's edge");
  expect_refused(
      put("two.msh", two_hex_msh(kEnt, "1 1 8 2\n3 2 8 13\n4 8 2 14\n", 1, 2)),
      "two midedge lines on the edge node 8-node 2");
  expect_refused(put("rep.msh", two_hex_msh(kEnt, "1 1 8 1\n3 2 8 8\n", 1, 1)),
                 "midedge line with a repeated node");
  expect_refused(
      put("corner.msh", two_hex_msh(kEnt, "1 1 8 1\n3 2 8 5\n", 1, 1)),
      "hexahedron 1: slot 17 holds one of the hex's corners");
  expect_refused(put("short.msh", two_hex_msh(kEnt, "1 1 8 1\n3 2 8\n", 1, 1)),
                 "expected node tag|missing node");
  expect_refused(
      put("type.msh", two_hex_msh(kEnt, "1 1 1 1\n3 2 8\n", 1, 1)),
      "tthex:midedge holds elements of type 1, expected 3-node lines");
  expect_refused(
      put("node.msh", two_hex_msh(kEnt, "1 1 8 1\n3 2 8 99\n", 1, 1)),
      "names missing node 99");
  // a midface quad whose midedge nodes are not the lines'
  expect_refused(
      put("quad.msh",
          two_hex_msh(kEnt, "2 1 10 1\n3 2 5 11 8 15 16 17 18 14\n", 1, 1)),
      "missing node 15");
  expect_refused(
      put("quad2.msh",
          two_hex_msh(kEnt,
                      "1 1 8 1\n3 2 8 13\n2 1 10 1\n4 2 5 11 8 1 1 1 13 14\n",
                      2, 2)),
      "midface quad: the midedge node of its edge node 2-node 5 is not the one "
      "of the midedge lines");
}

}  // namespace
