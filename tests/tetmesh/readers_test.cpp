// Tet-mesh readers: files written by real software (gmsh at test time, the
// TetGen executable, FreeCAD decks, CGAL, meshio), agreement across formats,
// and malformed input (every truncation, wrong counts, bad ids, bad numbers,
// garbage): always InvalidInput naming the file and the line.
#include "core/error.h"
#include "core/file_io.h"
#include "tetmesh/tet_io.h"
#include "tetmesh/validate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <unistd.h>

namespace tthex {
namespace {

namespace fs = std::filesystem;
const std::string kData = TTHEX_DATA_DIR "/";

class Readers : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tthex_readers_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& n) const { return (dir_ / n).string(); }
  std::string put(const std::string& n, const std::string& text) const {
    std::ofstream(path(n), std::ios::binary) << text;
    return path(n);
  }
  bool run(const std::string& cmd) const {
    return std::system(
               ("cd '" + dir_.string() + "' && " + cmd + " > /dev/null 2>&1")
                   .c_str()) == 0;
  }
  fs::path dir_;
};

// Material partition as a sorted list of element counts.
std::vector<std::size_t> partition(const TetFile& f) {
  std::map<int, std::size_t> m;
  for (int x : f.materials) ++m[x];
  std::vector<std::size_t> r;
  for (const auto& [k, n] : m) r.push_back(n);
  std::sort(r.begin(), r.end());
  return r;
}

double volume(const TetFile& f) { return to_tet_mesh(f).total_volume(); }

void expect_sample_tet(const TetFile& f, const std::string& what,
                       std::int64_t base) {
  SCOPED_TRACE(what);
  ASSERT_EQ(f.tets.size(), 1u);
  EXPECT_NEAR(volume(f), 1.0 / 6.0, 1e-15);
  std::vector<std::int64_t> ids;
  for (std::uint32_t v : f.tets[0]) ids.push_back(f.node_ids[v]);
  EXPECT_EQ(
      ids, (std::vector<std::int64_t>{4 + base, 5 + base, 7 + base, 8 + base}));
  EXPECT_EQ(f.materials[0], 2);
  EXPECT_EQ(f.points[f.tets[0][3]], Point(0.5, 0.5, 2));
}

TEST_F(Readers, SamplesFromGmshAndMeshio) {
  const std::string d = kData + "formats/";
  expect_sample_tet(read_tet_file(d + "g.unv"), "g.unv", 1);
  expect_sample_tet(read_tet_file(d + "g.inp"), "g.inp", 1);
  expect_sample_tet(read_tet_file(d + "g.mesh"), "g.mesh", 1);
  expect_sample_tet(read_tet_file(d + "m.mesh"), "m.mesh", 1);
  expect_sample_tet(read_tet_file(d + "g.vtk"), "g.vtk", 0);
  expect_sample_tet(read_tet_file(d + "m.vtk"), "m.vtk", 0);
  expect_sample_tet(read_tet_file(d + "m.ele"), "m.ele", 0);
  expect_sample_tet(read_tet_file(d + "m.node"), "m.node", 0);
  EXPECT_EQ(read_tet_file(d + "g.unv").skipped_elements, 1u);  // the hex
  EXPECT_EQ(read_tet_file(d + "g.unv").material_names.at(2), "PhysicalVolume2");
}

TEST_F(Readers, FreeCadDecks) {
  const TetFile c = read_tet_file(kData + "constraint_centrif.inp");
  EXPECT_EQ(c.points.size(), 3195u);
  EXPECT_EQ(c.tets.size(), 7728u);
  EXPECT_EQ(c.material_names.at(1), "Steel_Scotty");
  EXPECT_EQ(c.material_names.at(2), "Steel_Std");
  EXPECT_EQ(partition(c), (std::vector<std::size_t>{3857, 3871}));
  EXPECT_EQ(c.tet_ids.front(), 7737);  // element ids kept
  const TetProblems p = check_tet_mesh(to_tet_mesh(c));
  EXPECT_TRUE(p.inverted.empty());
  EXPECT_EQ(p.components, 2u);  // two bodies sharing no node: refused
  EXPECT_TRUE(p.unrepairable());

  const TetFile b = read_tet_file(kData + "box_static.inp");
  EXPECT_EQ(b.tets.size(), 129u);
  EXPECT_EQ(b.quadratic_tets, 129u);
  EXPECT_NEAR(volume(b), 1000.0, 1e-9);
  EXPECT_TRUE(check_tet_mesh(to_tet_mesh(b)).ok());
  ASSERT_FALSE(b.warnings.empty());

  // the same 10-node tet as UNV 118 (interleaved) and C3D10: same corners
  const TetFile u = read_tet_file(kData + "tetra10_mesh.unv");
  const TetFile i = read_tet_file(kData + "tetra10_mesh.inp");
  ASSERT_EQ(u.tets.size(), 1u);
  ASSERT_EQ(i.tets.size(), 1u);
  std::set<std::int64_t> cu, ci;
  for (std::uint32_t v : u.tets[0]) cu.insert(u.node_ids[v]);
  for (std::uint32_t v : i.tets[0]) ci.insert(i.node_ids[v]);
  EXPECT_EQ(cu, ci);
  EXPECT_EQ(cu, (std::set<std::int64_t>{1, 2, 3, 4}));
  EXPECT_NEAR(volume(u), 432.0, 1e-9);
  EXPECT_NEAR(volume(i), 432.0, 1e-9);
  EXPECT_EQ(u.points.size(), 4u);  // midside nodes dropped
}

TEST_F(Readers, CgalMedit) {
  const TetFile f = read_tet_file(kData + "sphere_tets.mesh");
  EXPECT_EQ(f.points.size(), 757u);
  EXPECT_EQ(f.tets.size(), 3586u);
  EXPECT_EQ(f.skipped_elements, 694u);
  EXPECT_TRUE(check_tet_mesh(to_tet_mesh(f)).ok());
}

TEST_F(Readers, TetGenExecutable) {
  fs::copy_file(kData + "example.poly", path("example.poly"));
  if (!run("tetgen -pqA example.poly")) GTEST_SKIP() << "tetgen not runnable";
  const TetFile f = read_tet_file(path("example.1.ele"));
  EXPECT_EQ(f.tets.size(), 672u);
  EXPECT_EQ(partition(f), (std::vector<std::size_t>{22, 650}));
  EXPECT_TRUE(check_tet_mesh(to_tet_mesh(f)).ok());
  // the same through the .node name; .face checked
  EXPECT_EQ(read_tet_file(path("example.1.node")).tets.size(), 672u);
  // quadratic output: same corners, same volume
  ASSERT_TRUE(run("tetgen -pqAo2 example.poly"));
  const TetFile q = read_tet_file(path("example.1.ele"));
  EXPECT_EQ(q.tets.size(), f.tets.size());
  EXPECT_EQ(q.quadratic_tets, f.tets.size());
  EXPECT_NEAR(volume(q), volume(f), 1e-12 * volume(f));
}

// gmsh writes two volumes (two materials) in every format it has.
TEST_F(Readers, GmshFormatsAgree) {
  put("two.geo",
      "SetFactory(\"OpenCASCADE\");\n"
      "Box(1) = {0, 0, 0, 1, 1, 1};\nBox(2) = {1, 0, 0, 1, 1, 1};\n"
      "Coherence;\n"
      "Physical Volume(\"steel\", 1) = {1};\n"
      "Physical Volume(\"alu\", 2) = {2};\n"
      "Mesh.CharacteristicLengthMax = 0.3;\n");
  const std::vector<std::pair<std::string, std::string>> outs = {
      {"unv", "two.unv"},
      {"inp", "two.inp"},
      {"mesh", "two.mesh"},
      {"vtk", "two.vtk"},
      {"vtk -bin", "twob.vtk"}};
  for (const auto& [fmt, out] : outs)
    if (!run("gmsh -3 two.geo -format " + fmt + " -o " + out))
      GTEST_SKIP() << "gmsh not runnable";
  const TetFile ref = read_tet_file(path("two.unv"));
  ASSERT_GT(ref.tets.size(), 100u);
  EXPECT_NEAR(volume(ref), 2.0, 1e-12);
  EXPECT_EQ(partition(ref).size(), 2u);
  EXPECT_EQ(ref.material_names.at(1), "steel");
  EXPECT_TRUE(check_tet_mesh(to_tet_mesh(ref)).ok());
  for (const auto& [fmt, out] : outs) {
    SCOPED_TRACE(out);
    const TetFile f = read_tet_file(path(out));
    EXPECT_EQ(f.tets.size(), ref.tets.size());
    EXPECT_EQ(f.points.size(), ref.points.size());
    EXPECT_NEAR(volume(f), volume(ref), 1e-12);
    EXPECT_EQ(partition(f), partition(ref));
    // same elements in the same order: per-tet volumes agree
    const TetMesh a = to_tet_mesh(f), b = to_tet_mesh(ref);
    for (std::size_t t = 0; t < a.num_tets(); t += 37)
      EXPECT_NEAR(a.volume(TetId(t)), b.volume(TetId(t)), 1e-12);
  }
}

// .inp materials: *SOLID SECTION sets win, else the *ELSET blocks that
// partition the volume elements, else one per *ELEMENT block's ELSET;
// PhysicalVolumeN (gmsh) and MAT<N>[_NAME] (tthex export) name material N.
TEST_F(Readers, InpMaterialRules) {
  // four tets in two *ELEMENT blocks per elementary volume, as gmsh writes
  // them: Volume1..4 on the element lines, PhysicalVolume1/2 apart
  std::string nodes = "*NODE\n";
  for (int i = 0; i < 8; ++i)
    nodes += std::to_string(i + 1) + ", " + std::to_string(i) + ", 0, 0\n";
  for (int i = 0; i < 8; ++i)
    nodes += std::to_string(i + 9) + ", " + std::to_string(i) + ", 1, 0\n";
  nodes += "17, 0, 0, 1\n";
  std::string els;
  for (int v = 0; v < 4; ++v) {
    els += "*ELEMENT, TYPE=C3D4, ELSET=Volume" + std::to_string(v + 1) + "\n";
    const int a = 2 * v + 1;
    els += std::to_string(v + 1) + ", " + std::to_string(a) + ", " +
           std::to_string(a + 1) + ", " + std::to_string(a + 8) + ", 17\n";
  }
  const std::string phys =
      "*ELSET, ELSET=PhysicalVolume1\n1, 2\n*ELSET, ELSET=PhysicalVolume2\n3, "
      "4\n";
  auto mats = [&](const std::string& text) {
    const TetFile f = read_tet_file(put("m.inp", text));
    return f.materials;
  };
  // no sets apart: one material per *ELEMENT block
  EXPECT_EQ(mats(nodes + els), (std::vector<int>{1, 2, 3, 4}));
  // the physical sets partition the tets: they win (gmsh's tags)
  EXPECT_EQ(mats(nodes + els + phys), (std::vector<int>{1, 1, 2, 2}));
  // an "all" set beside them changes nothing
  EXPECT_EQ(mats(nodes + els + "*ELSET, ELSET=EALL\n1, 2, 3, 4\n" + phys),
            (std::vector<int>{1, 1, 2, 2}));
  // sets that overlap are no partition: back to the *ELEMENT blocks
  EXPECT_EQ(mats(nodes + els + phys + "*ELSET, ELSET=Odd\n1, 3\n"),
            (std::vector<int>{1, 2, 3, 4}));
  // *SOLID SECTION wins over both; its materials count 1, 2, ... in order
  const TetFile s = read_tet_file(put(
      "s.inp", nodes + els + phys +
                   "*SOLID SECTION, ELSET=Volume4, MATERIAL=Steel\n"
                   "*SOLID SECTION, ELSET=PhysicalVolume1, MATERIAL=Alu\n"));
  EXPECT_EQ(s.materials, (std::vector<int>{2, 2, 0, 1}));
  EXPECT_EQ(s.material_names.at(1), "Steel");
  EXPECT_EQ(s.material_names.at(2), "Alu");
  // tthex export's MAT<N>[_NAME]
  const TetFile t = read_tet_file(put(
      "t.inp", nodes + els +
                   "*ELSET, ELSET=MAT0\n1, 2\n*ELSET, ELSET=MAT7_STEEL\n3, 4\n"
                   "*SOLID SECTION, ELSET=MAT0, MATERIAL=MAT0\n"
                   "*SOLID SECTION, ELSET=MAT7_STEEL, MATERIAL=MAT7_STEEL\n"));
  EXPECT_EQ(t.materials, (std::vector<int>{0, 0, 7, 7}));
  EXPECT_EQ(t.material_names.at(7), "STEEL");
  EXPECT_EQ(t.material_names.count(0), 0u);
  // a section naming no set
  try {
    read_tet_file(
        put("u.inp", nodes + els + "*SOLID SECTION, ELSET=Nope, MATERIAL=X\n"));
    ADD_FAILURE() << "read";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "line 27: *SOLID SECTION names undefined element set 'NOPE'"),
              std::string::npos)
        << e.what();
  }
}

// ---- malformed input ---------------------------------------------------

struct Sample {
  std::string name, text;
};

std::vector<Sample> small_files() {
  return {
      {"s.inp",
       "*HEADING\nsmall\n*NODE, NSET=NALL\n1, 0, 0, 0\n2, 1, 0, 0\n3, 0, 1, 0\n"
       "4, 0, 0, 1\n*ELEMENT, TYPE=C3D4, ELSET=A\n1, 1, 2, 3, 4\n"
       "*SOLID SECTION, ELSET=A, MATERIAL=STEEL\n"},
      {"s.unv",
       "    -1\n  2411\n         1         1         1        11\n"
       "   0.0D+00   0.0D+00   0.0D+00\n         2         1         1        "
       "11\n"
       "   1.0D+00   0.0D+00   0.0D+00\n         3         1         1        "
       "11\n"
       "   0.0D+00   1.0D+00   0.0D+00\n         4         1         1        "
       "11\n"
       "   0.0D+00   0.0D+00   1.0D+00\n    -1\n    -1\n  2412\n"
       "         1       111         1         1         7         4\n"
       "         1         2         3         4\n    -1\n"},
      {"s.mesh",
       "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 1\n1 0 0 1\n"
       "0 1 0 1\n0 0 1 1\nTetrahedra\n1\n1 2 3 4 7\nEnd\n"},
      {"s.vtk",
       "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
       "POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\n"
       "CELL_TYPES 1\n10\nCELL_DATA 1\nSCALARS CellEntityIds int 1\n"
       "LOOKUP_TABLE default\n3\n"},
      {"s.cdb",
       "/PREP7\nET,1,285\nNBLOCK,6,SOLID,4,4\n(3i9,6e21.13e3)\n"
       "        1        0        0  0.0000000000000E+00  0.0000000000000E+00  "
       "0.0000000000000E+00\n"
       "        2        0        0  1.0000000000000E+00\n"
       "        3        0        0  0.0000000000000E+00  1.0000000000000E+00\n"
       "        4        0        0  0.0000000000000E+00  0.0000000000000E+00  "
       "1.0000000000000E+00\n"
       "N,R5.3,LOC,       -1,\nEBLOCK,19,SOLID,1,1\n(19i9)\n"
       "        5        1        1        1        0        0        0        "
       "0"
       "        4        0        1        1        2        3        4\n"
       "       -1\n"},
      {"s.ans",
       "/PREP7\nET,1,45\nN,1,0,0,0\nN,2,1,0,0\nN,3,0,1,0\nN,4,0,0,1\n"
       "TYPE,1\nMAT,3\nEN,1,1,2,3,3,4,4,4,4\n"},
  };
}

TEST_F(Readers, SmallFilesOfEveryFormat) {
  for (const Sample& s : small_files()) {
    SCOPED_TRACE(s.name);
    const TetFile f = read_tet_file(put(s.name, s.text));
    ASSERT_EQ(f.tets.size(), 1u);
    EXPECT_NEAR(volume(f), 1.0 / 6.0, 1e-15);
    EXPECT_NE(f.materials[0], 0);
  }
}

void expect_line_error(const std::string& p, const std::string& what,
                       const std::string& needle = "") {
  try {
    const TetFile f = read_tet_file(p);
    ADD_FAILURE() << what << ": accepted (" << f.tets.size() << " tets)";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p + ": line "), std::string::npos) << what << ": " << m;
    if (!needle.empty()) {
      EXPECT_NE(m.find(needle), std::string::npos) << what << ": " << m;
    }
    EXPECT_EQ(m.find('\n'), std::string::npos) << what << ": one line";
  }
}

// Every truncation: either a clear error naming file and line, or (cut at a
// record boundary) a smaller valid mesh. Never a crash or another exception.
TEST_F(Readers, EveryTruncation) {
  for (const Sample& s : small_files()) {
    for (std::size_t n = 0; n < s.text.size(); ++n) {
      const std::string p = put(s.name, s.text.substr(0, n));
      try {
        const TetFile f = read_tet_file(p);
        EXPECT_LE(f.tets.size(), 1u);
      } catch (const InvalidInput& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(p + ": line "), std::string::npos)
            << s.name << " cut at " << n << ": " << m;
      }
    }
  }
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const std::size_t at = s.find(a);
  EXPECT_NE(at, std::string::npos) << a;
  if (at != std::string::npos) s.replace(at, a.size(), b);
  return s;
}

TEST_F(Readers, MalformedInp) {
  const std::string t = small_files()[0].text;
  auto bad = [&](const std::string& a, const std::string& b,
                 const std::string& needle) {
    expect_line_error(put("bad.inp", replace(t, a, b)), a + " -> " + b, needle);
  };
  bad("1, 1, 2, 3, 4", "1, 1, 2, 3, 9", "missing node 9");
  bad("2, 1, 0, 0", "-2, 1, 0, 0", "negative node id");
  bad("2, 1, 0, 0", "1, 1, 0, 0", "duplicate node id 1");
  bad("3, 0, 1, 0", "3, 0, x1, 0", "expected coordinate");
  bad("3, 0, 1, 0", "3, 0, 1e999, 0", "out of range");
  bad("3, 0, 1, 0", "3, 0, nan, 0", "");
  bad("1, 1, 2, 3, 4", "1, 1, 2, 3", "has 3 nodes");
  bad("1, 1, 2, 3, 4", "1, 1, 2, 3, 4, 5", "has 5 nodes");
  bad("ELSET=A, MATERIAL", "ELSET=B, MATERIAL", "undefined element set");
  bad("1, 1, 2, 3, 4", "1, 1, 2, 3, 99999999999999999999", "out of range");
  expect_line_error(put("bad.inp", t + "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n"),
                    "duplicate element", "duplicate element id 1");
}

TEST_F(Readers, MalformedUnv) {
  const std::string t = small_files()[1].text;
  auto bad = [&](const std::string& a, const std::string& b,
                 const std::string& needle) {
    expect_line_error(put("bad.unv", replace(t, a, b)), a + " -> " + b, needle);
  };
  bad("         1         2         3         4\n",
      "         1         2         3         5\n", "missing node 5");
  bad("   1.0D+00   0.0D+00   0.0D+00", "   1.0Q+00   0.0D+00   0.0D+00",
      "expected coordinate");
  bad("         4         1         1        11",
      "         3         1         1        11", "duplicate node id 3");
  bad("        7         4\n", "        7         5\n", "nodes");
  bad("  2412\n",
      "  2412\n         2       111         1         1         7         4\n",
      "");
  expect_line_error(put("bad.unv", t.substr(0, t.size() - 7)), "no closing -1",
                    "");
}

TEST_F(Readers, MalformedMeditVtkTetgenAnsys) {
  const auto f = small_files();
  expect_line_error(put("b.mesh", replace(f[2].text, "1 2 3 4 7", "1 2 3 5 7")),
                    "medit missing", "missing vertex 5");
  expect_line_error(
      put("b.mesh", replace(f[2].text, "Vertices\n4", "Vertices\n99999999999")),
      "medit count", "exceeds");
  expect_line_error(
      put("b.mesh", replace(f[2].text, "Tetrahedra\n1", "Tetrahedra\n2")),
      "medit wrong count", "");
  expect_line_error(put("b.mesh", replace(f[2].text, "0 1 0 1", "0 abc 0 1")),
                    "medit token", "expected y coordinate");
  expect_line_error(put("b.vtk", replace(f[3].text, "4 0 1 2 3", "4 0 1 2 4")),
                    "vtk missing", "missing point 4");
  expect_line_error(put("b.vtk", replace(f[3].text, "CELLS 1 5", "CELLS 1 6")),
                    "vtk size", "");
  expect_line_error(put("b.vtk", replace(f[3].text, "POINTS 4", "POINTS -4")),
                    "vtk negative", "negative");
  expect_line_error(put("b.cdb", replace(f[4].text, "       -1\n", "")),
                    "cdb unterminated", "EBLOCK is not closed");
  expect_line_error(put("b.cdb", replace(f[4].text, "(19i9)", "(19x9)")),
                    "cdb format", "bad format item");
  expect_line_error(put("b.cdb", replace(f[4].text, "        3        4\n",
                                         "        3        7\n")),
                    "cdb missing", "missing node 7");
  expect_line_error(put("b.ans", replace(f[5].text, "N,4,0,0,1", "N,4,0,0,z")),
                    "ans token", "expected coordinate");
  expect_line_error(put("b.ans", replace(f[5].text, "N,4,0,0,1", "N,3,0,0,1")),
                    "ans duplicate", "duplicate node id 3");
  // TetGen: missing node, wrong counts, bad ids
  put("t.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  put("t.ele", "1 4 0\n1 1 2 3 5\n");
  expect_line_error(path("t.ele"), "tetgen missing", "missing node 5");
  put("t.ele", "2 4 0\n1 1 2 3 4\n");
  expect_line_error(path("t.ele"), "tetgen count", "unexpected end of file");
  put("t.ele", "1 4 0\n1 1 2 3 4 9\n");
  expect_line_error(path("t.ele"), "tetgen extra", "more fields");
  put("t.ele", "1 4 0\n1 1 2 3 4\n");
  put("t.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n2 0 1 0\n4 0 0 1\n");
  expect_line_error(path("t.node"), "tetgen duplicate", "duplicate node id 2");
  put("t.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 inf\n");
  expect_line_error(path("t.node"), "tetgen inf", "not finite");
  put("t.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  EXPECT_EQ(read_tet_file(path("t.ele")).tets.size(), 1u);
}

TEST_F(Readers, BinaryGarbage) {
  std::string g;
  std::uint32_t x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1664525u + 1013904223u;
    g += static_cast<char>(x >> 24);
  }
  for (const char* n :
       {"g.inp", "g.unv", "g.mesh", "g.vtk", "g.cdb", "g.ele"}) {
    if (std::string(n) == "g.ele") put("g.node", g);
    try {
      const TetFile f = read_tet_file(put(n, g));
      EXPECT_TRUE(f.tets.empty()) << n;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(": line "), std::string::npos)
          << n << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace tthex
