#include "hexmesh/io/mesh_io.h"

#include "core/error.h"
#include "core/file_io.h"
#include "fixtures.h"
#include "hexmesh/generate.h"
#include "mesh_test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

using namespace tthex;
namespace fs = std::filesystem;

namespace {

const std::string kFormats = TTHEX_DATA_DIR "/formats/";

class MeshIo : public test::TempDirTest {};

bool same_bits(const Point& a, const Point& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

// A grid with awkward coordinates, several interleaved materials with names,
// dead nodes (gaps in the ids, one at the end), a dead cell and, optionally,
// transition slots.
HexMesh awkward_mesh(bool transitions) {
  HexMesh m = box_mesh(4, 3, 2, 0.4, 0.3, 0.2);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> d(-1e-3, 1e-3);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    Point p = m.point(NodeId(v));
    p += Point(d(rng), d(rng), d(rng)) * (1.0 / 3.0);
    if (v == 5) p[0] = 1e-300;
    if (v == 6) p[1] = -123456789.123456789;
    m.set_point(NodeId(v), p);
  }
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    m.set_material(CellId(c),
                   static_cast<int>((c * 7) % 3) + (c == 3 ? 10 : 0));
  m.material_names()[0] = "steel";
  m.material_names()[2] = "aluminium alloy 6061";
  // a mid-list dead node: add an unused node, kill it
  const NodeId extra = m.add_node(Point(9, 9, 9));
  const NodeId mid = m.add_node(Point(0.05, 0.0, 0.0));
  const NodeId face = m.add_node(Point(0.05, 0.05, 0.0));
  m.remove_node(extra);
  if (transitions) {
    m.set_slot(CellId(0), 8, mid);    // midedge (0,1)
    m.set_slot(CellId(0), 24, face);  // midface z-
    m.set_slot(CellId(5), 19, mid);
  }
  const NodeId tail = m.add_node(Point(7, 7, 7));
  m.remove_node(tail);
  m.remove_cell(CellId(7));
  return m;
}

// b must be a (re-read) copy of a: same live nodes with the same ids and
// bit-identical positions, live cells in order with the same corners and
// materials (and slots, when `slots`).
void expect_same(const HexMesh& a, const HexMesh& b, bool slots) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_cells(), b.num_cells());
  for (std::size_t v = 0; v < a.num_node_slots(); ++v) {
    const NodeId n(v);
    if (!a.is_alive(n)) {
      if (v < b.num_node_slots()) {
        EXPECT_FALSE(b.is_alive(n)) << v;
      }
      continue;
    }
    ASSERT_LT(v, b.num_node_slots());
    ASSERT_TRUE(b.is_alive(n)) << v;
    EXPECT_TRUE(same_bits(a.point(n), b.point(n))) << "node " << v;
  }
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.num_cell_slots(); ++i) {
    if (!a.is_alive(CellId(i))) continue;
    const CellId c(i), d(j++);
    ASSERT_TRUE(b.is_alive(d));
    EXPECT_EQ(a.corners(c), b.corners(d)) << "cell " << i;
    EXPECT_EQ(a.material(c), b.material(d)) << "cell " << i;
    if (slots) {
      for (int s = 8; s < 26; ++s) {
        EXPECT_EQ(a.slot(c, s), b.slot(d, s)) << i << " " << s;
      }
    }
  }
}

TEST_F(MeshIo, TthRoundTripKeepsEverything) {
  const HexMesh m = awkward_mesh(true);
  write_hex_mesh(m, path("a.tth"));
  const HexMesh r = read_hex_mesh(path("a.tth"));
  expect_same(m, r, true);
  EXPECT_EQ(r.material_names(), m.material_names());
  EXPECT_TRUE(r.is_transition(CellId(0)));
  EXPECT_EQ(r.num_slots_used(CellId(0)), 10);
  // writing the re-read mesh gives the same bytes
  write_tth(r, path("b.tth"));
  EXPECT_EQ(read_file(path("a.tth")), read_file(path("b.tth")));
}

TEST_F(MeshIo, MshRoundTrip) {
  // (awkward_mesh(true)'s slots are no function of its edges and faces: .msh
  // refuses them, graded_io_test.cpp)
  EXPECT_THROW(write_hex_mesh(awkward_mesh(true), path("t.msh")), InvalidInput);
  const HexMesh m = awkward_mesh(false);
  write_hex_mesh(m, path("a.msh"));
  const HexMesh r = read_hex_mesh(path("a.msh"));
  expect_same(m, r, false);
  EXPECT_EQ(r.material_names().at(0), "steel");
  EXPECT_EQ(r.material_names().at(2), "aluminium alloy 6061");
  // the writer's "material_<id>" for an unnamed material reads as no name
  EXPECT_EQ(
      read_file(path("a.msh")).find("\"material_1\"") != std::string::npos,
      true);
  EXPECT_EQ(r.material_names().count(1), 0u);
  EXPECT_EQ(r.material_names().count(10), 0u);
  EXPECT_EQ(r.material_names(), m.material_names());
  write_msh(r, path("b.msh"));
  EXPECT_EQ(read_file(path("a.msh")), read_file(path("b.msh")));
}

TEST_F(MeshIo, VtuRoundTripWithFields) {
  const HexMesh m = awkward_mesh(true);
  WriteOptions opt;
  std::vector<double> q;
  for (std::size_t i = 0; i < m.num_cells(); ++i)
    q.push_back(0.1 * static_cast<double>(i));
  opt.cell_fields.push_back({"scaled_jacobian", q});
  write_hex_mesh(m, path("a.vtu"), opt);
  const HexMesh r = read_hex_mesh(path("a.vtu"));
  expect_same(m, r, false);
  const std::string text = read_file(path("a.vtu"));
  EXPECT_NE(text.find("Name=\"scaled_jacobian\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"node_id\""), std::string::npos);
  opt.cell_fields[0].values.pop_back();
  EXPECT_THROW(write_hex_mesh(m, path("bad.vtu"), opt), InvalidInput);
  EXPECT_FALSE(fs::exists(path("bad.vtu")));
}

TEST_F(MeshIo, CrossFormatChain) {
  const HexMesh m = awkward_mesh(false);
  write_hex_mesh(m, path("a.msh"));
  write_hex_mesh(read_hex_mesh(path("a.msh")), path("b.vtu"));
  write_hex_mesh(read_hex_mesh(path("b.vtu")), path("c.tth"));
  expect_same(m, read_hex_mesh(path("c.tth")), true);
}

TEST_F(MeshIo, TetRoundTrip) {
  TetMesh t = test::cube_tets(0.3);
  TetMesh m;
  for (const Point& p : t.points()) m.add_node(p + Point(1.0 / 3, 0, 0));
  for (std::size_t i = 0; i < t.num_tets(); ++i)
    m.add_tet(t.tet(TetId(i)), static_cast<int>(i % 2) + 1);
  m.material_names()[1] = "core";
  for (const char* ext : {".vtu", ".msh"}) {
    const std::string p = path(std::string("t") + ext);
    write_tet_mesh(m, p);
    const TetMesh r = read_tet_mesh(p);
    ASSERT_EQ(r.num_nodes(), m.num_nodes()) << ext;
    ASSERT_EQ(r.num_tets(), m.num_tets()) << ext;
    for (std::size_t v = 0; v < m.num_nodes(); ++v)
      EXPECT_TRUE(same_bits(m.point(NodeId(v)), r.point(NodeId(v))));
    for (std::size_t i = 0; i < m.num_tets(); ++i) {
      EXPECT_EQ(m.tet(TetId(i)), r.tet(TetId(i)));
      EXPECT_EQ(m.material(TetId(i)), r.material(TetId(i)));
    }
    EXPECT_THROW(read_hex_mesh(p), InvalidInput);
    MeshFile f = read_mesh(p);
    EXPECT_TRUE(f.tets && !f.hexes);
  }
  EXPECT_THROW(write_tet_mesh(m, path("t.tth")), InvalidInput);
}

TEST_F(MeshIo, EmptyMeshRoundTrips) {
  HexMesh m;
  for (const char* ext : {".vtu", ".msh", ".tth"}) {
    write_hex_mesh(m, path(std::string("e") + ext));
    const HexMesh r = read_hex_mesh(path(std::string("e") + ext));
    EXPECT_EQ(r.num_cells(), 0u) << ext;
    EXPECT_EQ(r.num_nodes(), 0u) << ext;
  }
}

void expect_sample(const MeshContents& c, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(c.points.size(), 9u);
  ASSERT_EQ(c.hexes.size(), 1u);
  ASSERT_EQ(c.tets.size(), 1u);
  EXPECT_EQ(c.hexes[0], (std::array<std::uint32_t, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(c.tets[0], (std::array<std::uint32_t, 4>{4, 5, 7, 8}));
  EXPECT_EQ(c.hex_materials[0], 1);
  EXPECT_EQ(c.tet_materials[0], 2);
  EXPECT_EQ(c.points[8], Point(0.5, 0.5, 2));
  EXPECT_EQ(c.points[6], Point(1, 1, 1));
}

TEST_F(MeshIo, ReadsGmshAndMeshioSamples) {
  expect_sample(read_mesh_contents(kFormats + "g41.msh"), "g41.msh");
  expect_sample(read_mesh_contents(kFormats + "m22.msh"), "m22.msh");
  expect_sample(read_mesh_contents(kFormats + "m.vtu"), "m.vtu");
  for (const char* f : {"g41.msh", "m22.msh", "m.vtu"}) {
    try {
      read_mesh(kFormats + f);
      ADD_FAILURE() << f << " should be refused";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("mixed tets and hexes"),
                std::string::npos);
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos);
    }
  }
}

TEST_F(MeshIo, SkipsOtherElementKinds) {
  // gmsh-style 4.1 with boundary quads and points, sparse node tags
  const std::string msh41 =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Entities\n0 0 1 1\n7 0 0 0 1 1 0 0 0\n3 0 0 0 1 1 1 1 42 1 "
      "7\n$EndEntities\n"
      "$Comments\nanything $Nodes here\n$EndComments\n"
      "$Nodes\n1 8 10 80\n3 3 0 8\n10\n20\n30\n40\n50\n60\n70\n80\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n$EndNodes\n"
      "$Elements\n3 4 1 4\n2 7 3 1\n1 10 20 30 40\n0 7 15 1\n2 10\n"
      "3 3 5 2\n3 10 20 30 40 50 60 70 80\n4 10 20 30 40 50 60 70 80\n"
      "$EndElements\n";
  const MeshContents c = read_mesh_contents(put("s.msh", msh41));
  EXPECT_EQ(c.hexes.size(), 2u);
  EXPECT_EQ(c.skipped_elements, 2u);
  EXPECT_EQ(c.hex_materials[1], 42);
  const HexMesh m = read_hex_mesh(put("s.msh", msh41));
  EXPECT_EQ(m.num_cells(), 2u);
  EXPECT_EQ(m.num_nodes(), 8u);
  EXPECT_EQ(m.num_node_slots(), 80u);  // ids kept: tag - 1
  EXPECT_TRUE(m.is_alive(NodeId(79)));
  EXPECT_EQ(m.point(NodeId(19)), Point(1, 0, 0));

  const std::string msh22 =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n"
      "3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n3\n1 2 2 0 1 1 2 3\n"
      "2 4 2 0 5 1 2 3 4\n3 15 2 0 1 5\n$EndElements\n";
  const TetMesh t = read_tet_mesh(put("t.msh", msh22));
  EXPECT_EQ(t.num_tets(), 1u);
  EXPECT_EQ(t.material(TetId(0)), 5);  // elementary tag when physical is 0
}

// ---- VTK binary encodings -------------------------------------------------

std::string b64(const std::string& bytes) {
  static const char* k =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string r;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto x = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                   (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) |
                   std::uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) r += k[(x >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const auto x = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    r += k[(x >> 18) & 63];
    r += k[(x >> 12) & 63];
    r += "==";
  } else if (i + 2 == bytes.size()) {
    const auto x = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                   (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8);
    r += k[(x >> 18) & 63];
    r += k[(x >> 12) & 63];
    r += k[(x >> 6) & 63];
    r += '=';
  }
  return r;
}

template <class T>
std::string raw(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()),
                     v.size() * sizeof(T));
}

template <class H>
std::string with_header(const std::string& data) {
  const H n = static_cast<H>(data.size());
  return std::string(reinterpret_cast<const char*>(&n), sizeof n) + data;
}

// One unit hex plus a triangle, as VTK writes it in binary modes.
std::string vtk_binary_file(bool appended, bool raw_appended, bool u64,
                            bool separate_header) {
  const std::vector<double> pts = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                   0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  const std::vector<std::int64_t> conn = {0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2};
  const std::vector<std::int64_t> off = {8, 11};
  const std::vector<std::uint8_t> types = {12, 5};
  const std::vector<std::int32_t> mat = {3, 4};
  const std::vector<std::string> blobs = {raw(pts), raw(conn), raw(off),
                                          raw(types), raw(mat)};
  auto enc = [&](const std::string& d) {
    const std::string h =
        u64 ? with_header<std::uint64_t>(d) : with_header<std::uint32_t>(d);
    if (!separate_header) return b64(h);
    return b64(h.substr(0, u64 ? 8 : 4)) + b64(d);
  };
  std::string app;
  std::vector<std::size_t> offsets;
  std::vector<std::string> inl;
  for (const auto& d : blobs) {
    offsets.push_back(app.size());
    if (raw_appended)
      app +=
          u64 ? with_header<std::uint64_t>(d) : with_header<std::uint32_t>(d);
    else
      app += enc(d);
    inl.push_back(enc(d));
  }
  auto arr = [&](const char* type, const char* name, int comp, std::size_t k) {
    std::string s = std::string("<DataArray type=\"") + type + "\" Name=\"" +
                    name + "\" NumberOfComponents=\"" + std::to_string(comp) +
                    "\"";
    if (appended)
      return s + " format=\"appended\" offset=\"" + std::to_string(offsets[k]) +
             "\"/>\n";
    return s + " format=\"binary\">\n  " + inl[k] + "\n</DataArray>\n";
  };
  std::string f = std::string(
                      "<?xml version=\"1.0\"?>\n<!-- written like VTK -->\n"
                      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                      "byte_order=\"LittleEndian\" header_type=\"") +
                  (u64 ? "UInt64" : "UInt32") +
                  "\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"8\" NumberOfCells=\"2\">\n<CellData "
                  "Scalars=\"material\">\n" +
                  arr("Int32", "material", 1, 4) + "</CellData>\n<Points>\n" +
                  arr("Float64", "Points", 3, 0) + "</Points>\n<Cells>\n" +
                  arr("Int64", "connectivity", 1, 1) +
                  arr("Int64", "offsets", 1, 2) + arr("UInt8", "types", 1, 3) +
                  "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  if (appended)
    f += std::string("<AppendedData encoding=\"") +
         (raw_appended ? "raw" : "base64") + "\">\n   _" + app +
         "\n</AppendedData>\n";
  return f + "</VTKFile>\n";
}

TEST_F(MeshIo, ReadsVtkBinaryEncodings) {
  int k = 0;
  for (bool appended : {false, true})
    for (bool rawa : {false, true})
      for (bool u64 : {false, true})
        for (bool sep : {false, true}) {
          if (!appended && rawa) continue;
          const std::string name = "b" + std::to_string(k++) + ".vtu";
          SCOPED_TRACE(name + (appended ? " appended" : " inline") +
                       (rawa ? " raw" : " base64") +
                       (u64 ? " UInt64" : " UInt32") +
                       (sep ? " separate header" : ""));
          const MeshContents c = read_mesh_contents(
              put(name, vtk_binary_file(appended, rawa, u64, sep)));
          ASSERT_EQ(c.points.size(), 8u);
          ASSERT_EQ(c.hexes.size(), 1u);
          EXPECT_EQ(c.skipped_elements, 1u);
          EXPECT_EQ(c.hexes[0],
                    (std::array<std::uint32_t, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
          EXPECT_EQ(c.hex_materials[0], 3);
          EXPECT_EQ(c.points[6], Point(1, 1, 1));
        }
}

// ---- malformed input -------------------------------------------------------

struct Bad {
  const char* name;
  std::string text;
  const char* says;  // part of the message
};

const std::string kMshHead = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
const std::string kMshNodes =
    "$Nodes\n1 8 1 8\n3 1 0 8\n1\n2\n3\n4\n5\n6\n7\n8\n0 0 0\n1 0 0\n1 1 0\n"
    "0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n$EndNodes\n";
const std::string kMshElems =
    "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8\n$EndElements\n";
const std::string kTthHead = "TTHEX 1\nMATERIALS 1\n0 steel\nNODES 8\n";
const std::string kTth2 = "TTHEX 1\nMATERIALS 0\nNODES 2\n";
const std::string kTthNodes =
    "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n";
const std::string kTthZeros = " 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
const std::string kVtuHead =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
    "version=\"1.0\">\n"
    "<UnstructuredGrid>\n";

std::string vtu(const std::string& np, const std::string& points,
                const std::string& conn, const std::string& types = "12") {
  return kVtuHead + "<Piece NumberOfPoints=\"" + np +
         "\" NumberOfCells=\"1\">\n"
         "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"ascii\">" +
         points +
         "</DataArray></Points>\n<Cells>\n"
         "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" +
         conn +
         "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
         "format=\"ascii\">8</DataArray>\n"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
         types +
         "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}
const std::string kPts8 = "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1";

std::vector<Bad> bad_cases() {
  std::string garbage;
  std::mt19937 rng(7);
  for (int i = 0; i < 4000; ++i) garbage += static_cast<char>(rng() & 0xff);
  return {
      {"trunc_nodes.msh", kMshHead + "$Nodes\n1 8 1 8\n3 1 0 8\n1\n2\n3\n",
       "exceeds"},
      {"trunc_nodes2.msh",
       kMshHead + "$Nodes\n1 2 1 2\n3 1 0 2\n1\n2\n0 0 0\n1 0 0\n"
                  "$EndNodes\n$Elements\n1 1 1 1\n3 1 4 1\n1 1 2",
       "end of file"},
      {"wrong_count.msh",
       kMshHead + "$Nodes\n1 9 1 8\n3 1 0 8\n1\n2\n3\n4\n5\n6\n7\n8\n"
                  "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 "
                  "1\n$EndNodes\n",
       "announced"},
      {"word.msh",
       kMshHead + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 zero 0\n$EndNodes\n",
       "line 8"},
      {"nan.msh",
       kMshHead + "$Nodes\n1 1 1 1\n3 1 0 1\n1\nnan 0 0\n$EndNodes\n",
       "not finite"},
      {"inf.msh",
       kMshHead + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 inf 0\n$EndNodes\n",
       "not finite"},
      {"missing_node.msh",
       kMshHead + kMshNodes +
           "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 9\n$EndElements\n",
       "missing node 9"},
      {"dup_node.msh",
       kMshHead + "$Nodes\n1 2 1 1\n3 1 0 2\n1\n1\n0 0 0\n1 0 0\n$EndNodes\n",
       "duplicate node tag"},
      {"neg_node.msh",
       kMshHead + "$Nodes\n1 1 1 1\n3 1 0 1\n-4\n0 0 0\n$EndNodes\n",
       "out of range"},
      {"huge.msh", kMshHead + "$Nodes\n1 900000000000 1 9\n3 1 0 8\n",
       "exceeds"},
      {"huge_elems.msh",
       kMshHead + kMshNodes + "$Elements\n1 99999999999 1 1\n", "exceeds"},
      {"extra_node.msh",
       kMshHead + kMshNodes +
           "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8 8\n$EndElements\n",
       "more than 8"},
      {"no_end.msh",
       kMshHead + kMshNodes +
           "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 5 6 7 8\n",
       "$EndElements"},
      {"elems_first.msh", kMshHead + kMshElems + kMshNodes, "before $Nodes"},
      {"version.msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", "version"},
      {"binary.msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n", "binary"},
      {"garbage.msh", kMshHead + garbage, "line"},
      {"allgarbage.msh", garbage, "line 1"},
      {"empty.msh", "", "end of file"},
      {"trunc.tth", kTthHead + "1 0 0 0\n2 1 0", "exceeds"},
      {"trunc2.tth", kTth2 + "1 0 0 0\n2 1 0.5e", "expected y coordinate"},
      {"bad_version.tth", "TTHEX 7\n", "version"},
      {"not.tth", "hello\n", "TTHEX"},
      {"nan.tth", kTth2 + "1 nan 0 0\n2 0 0 0\n", "not finite"},
      {"dup.tth", kTth2 + "1 0 0 0\n1 1 0 0\n", "duplicate node id"},
      {"order.tth", kTth2 + "2 0 0 0\n1 1 0 0\n", "increase"},
      {"neg.tth", kTth2 + "-1 0 0 0\n1 0 0 0\n", "out of range"},
      {"huge.tth", "TTHEX 1\nMATERIALS 0\nNODES 99999999999\n", "exceeds"},
      {"huge_id.tth", "TTHEX 1\nMATERIALS 0\nNODES 1\n4000000000 0 0 0\n",
       "out of range"},
      {"missing.tth",
       kTthHead + kTthNodes + "HEXES 1\n1 0 1 2 3 4 5 6 7 9" + kTthZeros +
           "END\n",
       "missing node 9"},
      {"corner0.tth",
       kTthHead + kTthNodes + "HEXES 1\n1 0 1 2 3 4 5 6 7 0" + kTthZeros +
           "END\n",
       "corner slot 7"},
      {"hexid.tth",
       kTthHead + kTthNodes + "HEXES 1\n2 0 1 2 3 4 5 6 7 8" + kTthZeros +
           "END\n",
       "hex id 2"},
      {"slot27.tth",
       kTthHead + kTthNodes + "HEXES 1\n1 0 1 2 3 4 5 6 7 8 0" + kTthZeros +
           "END\n",
       "more than 26"},
      {"after.tth", kTthHead + kTthNodes + "HEXES 0\nEND\nmore\n", "after END"},
      {"matdup.tth", "TTHEX 1\nMATERIALS 2\n1 a\n1 b\nNODES 0\nHEXES 0\nEND\n",
       "twice"},
      {"garbage.tth", "TTHEX 1\n" + garbage, "line"},
      {"notvtk.vtu", "<html></html>", "VTKFile"},
      {"polydata.vtu", "<VTKFile type=\"PolyData\"></VTKFile>",
       "UnstructuredGrid"},
      {"huge.vtu", vtu("99999999999", kPts8, "0 1 2 3 4 5 6 7"), "exceed"},
      {"fewpts.vtu", vtu("8", "0 0 0 1", "0 1 2 3 4 5 6 7"), "values"},
      {"word.vtu",
       vtu("8", kPts8.substr(0, kPts8.size() - 1) + "x", "0 1 2 3 4 5 6 7"),
       "expected"},
      {"nan.vtu", vtu("8", "nan" + kPts8.substr(1), "0 1 2 3 4 5 6 7"),
       "not finite"},
      {"conn.vtu", vtu("8", kPts8, "0 1 2 3 4 5 6 8"), "missing point 8"},
      {"negconn.vtu", vtu("8", kPts8, "0 1 2 3 4 5 6 -1"), "missing point"},
      {"shorthex.vtu", vtu("8", kPts8, "0 1 2 3 4 5 6 7", "10"), "has 8 nodes"},
      {"trunc.vtu", vtu("8", kPts8, "0 1 2 3 4 5 6 7").substr(0, 300), "line"},
      {"badb64.vtu",
       kVtuHead + "<Piece NumberOfPoints=\"1\" NumberOfCells=\"0\">\n"
                  "<Points><DataArray type=\"Float64\" "
                  "NumberOfComponents=\"3\" format=\"binary\">"
                  "GAAAAA!!!!</DataArray></Points></Piece></UnstructuredGrid></"
                  "VTKFile>",
       "binary"},
      {"shortb64.vtu",
       kVtuHead + "<Piece NumberOfPoints=\"1\" NumberOfCells=\"0\">\n"
                  "<Points><DataArray type=\"Float64\" "
                  "NumberOfComponents=\"3\" format=\"binary\">"
                  "GAAAAA==AAAA</DataArray></Points></Piece></"
                  "UnstructuredGrid></VTKFile>",
       "truncated"},
      {"garbage.vtu", kVtuHead + garbage, "line"},
      {"unknown.xyz", "whatever", "unknown mesh format"},
  };
}

TEST_F(MeshIo, MalformedInputNamesFileAndLine) {
  for (const Bad& b : bad_cases()) {
    const std::string p = put(b.name, b.text);
    try {
      read_mesh(p);
      ADD_FAILURE() << b.name << ": no error";
    } catch (const InvalidInput& e) {
      const std::string w = e.what();
      EXPECT_EQ(w.rfind(p + ": ", 0), 0u) << b.name << ": " << w;
      EXPECT_NE(w.find(b.says), std::string::npos) << b.name << ": " << w;
      if (std::string(b.name) != "unknown.xyz") {
        EXPECT_NE(w.find(": line "), std::string::npos) << b.name << ": " << w;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << b.name << ": wrong exception: " << e.what();
    }
  }
}

// Truncations and byte flips of valid files: an error or a mesh, never a
// crash or another exception.
TEST_F(MeshIo, CorruptedFilesNeverCrash) {
  HexMesh m = awkward_mesh(true);
  std::mt19937 rng(3);
  for (const char* ext : {".tth", ".msh", ".vtu"}) {
    const std::string good = path(std::string("good") + ext);
    // .msh cannot hold awkward_mesh's slots (graded_io_test.cpp fuzzes a
    // graded .msh)
    write_hex_mesh(m, good, {.cell_fields = {}, .drop_transitions = true});
    const std::string text = read_file(good);
    const std::string p = path(std::string("bad") + ext);
    int errors = 0;
    for (int i = 0; i < 300; ++i) {
      std::string t = text;
      if (i < 100) {
        t.resize(rng() % t.size());
      } else {
        const int flips = 1 + static_cast<int>(rng() % 3);
        for (int k = 0; k < flips; ++k)
          t[rng() % t.size()] = static_cast<char>(rng() & 0xff);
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
    EXPECT_GE(errors, 100) << ext;  // every truncation is an error
  }
}

// ---- failed writes --------------------------------------------------------

TEST_F(MeshIo, FailedWriteLeavesNoFile) {
  const HexMesh m = awkward_mesh(true);
  for (const char* ext : {".vtu", ".msh", ".tth"}) {
    const std::string p = path(std::string("missing_dir/x") + ext);
    EXPECT_THROW(
        write_hex_mesh(m, p, {.cell_fields = {}, .drop_transitions = true}),
        IoError)
        << ext;
    EXPECT_FALSE(fs::exists(path("missing_dir"))) << ext;
  }
  HexMesh neg = box_mesh(1, 1, 1, 1, 1, 1);
  neg.set_material(CellId(0), -2);
  EXPECT_THROW(write_msh(neg, path("neg.msh")), InvalidInput);
  HexMesh dead = box_mesh(1, 1, 1, 1, 1, 1);
  dead.remove_node(NodeId(3));
  EXPECT_THROW(write_hex_mesh(dead, path("dead.tth")), InvalidInput);
  EXPECT_THROW(write_hex_mesh(dead, path("dead.vtu")), InvalidInput);
  EXPECT_THROW(write_hex_mesh(dead, path("dead.msh")), InvalidInput);
  EXPECT_THROW(write_hex_mesh(m, path("x.stl")), InvalidInput);
  EXPECT_TRUE(fs::is_empty(dir_)) << "a failed write left a file";
}

TEST_F(MeshIo, ReadErrorsForMissingFiles) {
  EXPECT_THROW(read_mesh(path("nothere.msh")), IoError);
  EXPECT_THROW(read_mesh(dir_.string() + "/"), InvalidInput);  // no extension
}

}  // namespace
