#include "surface/surface.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"

using namespace tthex;

namespace {

std::string data(const std::string& f) {
  return std::string(TTHEX_DATA_DIR) + "/" + f;
}

// A scratch file in a temporary folder removed at exit.
std::string scratch(const std::string& name) {
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() /
        ("tthex_surface_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return (dir.path / name).string();
}

std::string write(const std::string& name, const std::string& content) {
  const std::string p = scratch(name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

// Binary STL of s with the given 80-byte header text.
std::string binary_stl(const TriSurface& s, const std::string& header) {
  std::string d(80, ' ');
  std::memcpy(d.data(), header.data(),
              std::min<std::size_t>(80, header.size()));
  const auto n = static_cast<std::uint32_t>(s.triangles.size());
  d.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : s.triangles) {
    const Point nrm = (s.points[t[1]] - s.points[t[0]])
                          .cross(s.points[t[2]] - s.points[t[0]])
                          .normalized();
    float f[12];
    for (int c = 0; c < 3; ++c) f[c] = static_cast<float>(nrm[c]);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        f[3 + 3 * k + c] = static_cast<float>(s.points[t[k]][c]);
    d.append(reinterpret_cast<const char*>(f), sizeof f);
    d.append(2, '\0');
  }
  return d;
}

// The triangles of s as coordinate triples (for comparing two readings).
std::vector<std::array<Point, 3>> geometry(const TriSurface& s) {
  std::vector<std::array<Point, 3>> g;
  for (const auto& t : s.triangles)
    g.push_back({s.points[t[0]], s.points[t[1]], s.points[t[2]]});
  return g;
}

std::string read_file_for_test(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TriSurface unit_cube() { return read_off(data("cube.off")); }

// Expects f() to throw InvalidInput whose message names path and contains
// what.
template <class F>
void expect_invalid(F&& f, const std::string& path, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const char* kTriStl =
    "solid t\n"
    " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
    "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";

}  // namespace

// ---- reading ---------------------------------------------------------------

class ClosedSample : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedSample, ReadsAndIsSolid) {
  const std::string path = data(GetParam());
  TriSurface s = read_surface(path);
  const SurfaceReport r = check_solid(s);
  EXPECT_TRUE(r.ok()) << GetParam() << ": " << r.describe();
  EXPECT_EQ(r.border_edges, 0u);
  EXPECT_EQ(r.self_intersections, 0u);
  EXPECT_GT(r.area, 0);
  EXPECT_NE(r.volume, 0);
  const SurfaceReport q = require_solid(s, path);
  EXPECT_GT(q.volume, 0);
  EXPECT_NEAR(q.volume, std::abs(r.volume), 1e-12 * std::abs(r.volume));
  EXPECT_GT(signed_volume(s), 0);
}

INSTANTIATE_TEST_SUITE_P(Data, ClosedSample,
                         ::testing::Values("joint.off", "cube.off", "cross.off",
                                           "fandisk.off",
                                           "double-torus-example.off",
                                           "hinge.stl", "part1.stl"));

TEST(ReadOff, CubeCountsAndVolume) {
  const TriSurface s = unit_cube();
  EXPECT_EQ(s.points.size(), 8u);
  EXPECT_EQ(s.triangles.size(), 12u);
  const SurfaceReport r = check_solid(s);
  EXPECT_EQ(r.components, 1u);
  EXPECT_NEAR(std::abs(r.volume), 8.0, 1e-12);
  EXPECT_NEAR(r.area, 24.0, 1e-12);
}

TEST(ReadOff, QuadsAreFanSplit) {
  const TriSurface s = read_off(data("double-torus-example.off"));
  EXPECT_EQ(s.points.size(), 231u);
  EXPECT_EQ(s.triangles.size(),
            466u);  // 202 quads, 12 pentagons, 4 hexagons, 2 heptagons
  // the polygons as read, for TetGen's facets; the fan is theirs
  ASSERT_EQ(s.polygons.size(), 220u);
  std::size_t fan = 0;
  for (std::size_t f = 0, t = 0; f < s.polygons.size(); ++f) {
    const auto& p = s.polygons[f];
    fan += p.size() - 2;
    for (std::size_t i = 1; i + 1 < p.size(); ++i, ++t)
      EXPECT_EQ(s.triangles[t],
                (std::array<std::uint32_t, 3>{p[0], p[i], p[i + 1]}));
  }
  EXPECT_EQ(fan, s.triangles.size());
  // a surface of triangles alone keeps none
  EXPECT_TRUE(read_off(data("cube.off")).polygons.empty());
}

TEST(ReadOff, VariantsCommentsAndCountsOnHeaderLine) {
  const std::string p =
      write("variants.off",
            "# a comment\r\nCOFF 4 4 6 # counts on the header line\r\n"
            "0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\n0 1 0 1 1 1 1\n"
            "\n# blank and comment lines anywhere\n0 0 1 0 0 0 0\n"
            "3 0 2 1 255 0 0\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  const TriSurface s = read_off(p);
  EXPECT_EQ(s.triangles.size(), 4u);
  EXPECT_TRUE(check_solid(s).ok()) << check_solid(s).describe();
  const std::string q =
      write("noff.off",
            "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n"
            "3 0 1 2\n");
  EXPECT_EQ(read_off(q).triangles.size(), 1u);
}

TEST(ReadSurface, DispatchesByExtensionCaseInsensitive) {
  const std::string p = scratch("CUBE.OFF");
  std::filesystem::copy_file(data("cube.off"), p,
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(read_surface(p).triangles.size(), 12u);
  const std::string q = write("tri.StL", kTriStl);
  EXPECT_EQ(read_surface(q).triangles.size(), 1u);
  expect_invalid([&] { read_surface(write("x.ply", "ply\n")); }, "x.ply",
                 "unknown surface file extension");
  EXPECT_THROW(read_surface(scratch("missing.stl")), IoError);
}

TEST(ReadStl, BinaryWithSolidHeaderEqualsAscii) {
  for (const char* f : {"hinge.stl", "part1.stl"}) {
    const TriSurface a = read_stl(data(f));
    const std::string p =
        write(std::string("bin_") + f,
              binary_stl(a, "solid exported by some CAD tool"));
    const TriSurface b = read_stl(p);
    // the ASCII files hold floats printed with 7 digits: compare as floats
    ASSERT_EQ(a.triangles.size(), b.triangles.size()) << f;
    EXPECT_EQ(a.points.size(), b.points.size()) << f;
    const auto ga = geometry(a), gb = geometry(b);
    for (std::size_t t = 0; t < ga.size(); ++t)
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(static_cast<float>(ga[t][k][c]), gb[t][k][c]) << f << t;
    EXPECT_EQ(check_solid(b).ok(), check_solid(a).ok());
  }
}

TEST(ReadStl, BinaryCubeExact) {
  const TriSurface a = unit_cube();
  const TriSurface b =
      read_stl(write("cube_bin.stl", binary_stl(a, "solid cube")));
  EXPECT_EQ(b.points.size(), 8u);
  EXPECT_EQ(geometry(a), geometry(b));
  EXPECT_TRUE(check_solid(b).ok());
}

TEST(ReadStl, AsciiIsNotMistakenForBinary) {
  // 84 + 50n bytes with n read from bytes 80-83 would be a coincidence; an
  // ASCII file whose size does not match is read as ASCII.
  const TriSurface s = read_stl(data("hinge.stl"));
  EXPECT_GT(s.triangles.size(), 1000u);
  // Odd whitespace, CRLF, upper case, two solids, no names.
  const std::string p =
      write("mixed.stl",
            "SOLID\r\n\tFACET NORMAL 0 0 -1\r\n OUTER   LOOP\r\n VERTEX 0 0 0 "
            "VERTEX 0 1 0\r\nVERTEX 1 0 0\r\n ENDLOOP ENDFACET\r\nENDSOLID\r\n"
            "solid second part\nfacet normal nan nan nan outer loop\n"
            "vertex 0 0 0\nvertex +1e0 0 0\nvertex 0 0 1.0\nendloop\nendfacet\n"
            "endsolid second part\n");
  const TriSurface m = read_stl(p);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.points.size(), 4u);  // (0,0,0) and (1,0,0) merged
}

TEST(ReadStl, AsciiSizeCannotSpellBinary) {
  // Bytes 80-83 of an ASCII file are printable, so the triangle count they
  // spell is at least 0x20202020 and 84 + 50n exceeds 26 GB: an ASCII file
  // is never taken for binary by the size test.
  const std::string d = read_file_for_test(data("part1.stl"));
  std::uint32_t n = 0;
  std::memcpy(&n, d.data() + 80, 4);
  EXPECT_GE(n, 0x20202020u);
  EXPECT_NE(d.size(), 84 + 50 * static_cast<std::uint64_t>(n));
  EXPECT_GT(read_stl(data("part1.stl")).triangles.size(), 100u);
}

// ---- malformed input
// ---------------------------------------------------------

TEST(ReadStl, MalformedInputIsRefusedWithFileName) {
  struct Case {
    const char* name;
    std::string content;
    const char* what;
  };
  const std::string good = kTriStl;
  std::string truncated_bin = binary_stl(unit_cube(), "solid cube");
  truncated_bin.resize(truncated_bin.size() - 7);
  std::string nan_bin = binary_stl(unit_cube(), "binary");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_bin.data() + 84 + 50 * 3 + 16, &nan, 4);
  std::string huge_bin = binary_stl(unit_cube(), "binary");
  const std::uint32_t huge = 0xfffffff0u;
  std::memcpy(huge_bin.data() + 80, &huge, 4);
  std::string garbage(300, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i)
    garbage[i] = static_cast<char>((i * 7919u) % 251u);
  const Case cases[] = {
      {"empty.stl", "", "empty file"},
      {"blank.stl", "  \n\n", "empty file"},
      {"nosolid.stl", "hello world\n", "not an STL file"},
      {"nosolid_long.stl", std::string(100, 'x'),
       "neither ASCII STL nor binary"},
      {"short.stl", "solid", "missing 'endsolid'"},
      {"noend.stl", good.substr(0, good.find("endsolid")),
       "missing 'endsolid'"},
      {"cut.stl", good.substr(0, good.find("endloop")),
       "line 7: unexpected end of file: missing 'endloop'"},
      {"twoverts.stl",
       "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
       "endloop\nendfacet\nendsolid\n",
       "line 6: facet starting on line 2 has 2 vertices"},
      {"fourverts.stl",
       "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
       "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid\n",
       "more than 3 vertices"},
      {"word.stl", "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n",
       "line 4: "
       "expected coordinate, found 'zero'"},
      {"nan.stl",
       "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n",
       "line 5: non-finite coordinate 'nan'"},
      {"inf.stl",
       "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
       "-inf\n",
       "line 5: non-finite"},
      {"overflow.stl",
       "solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1e999\n",
       "line 4: non-finite"},
      {"noloop.stl", "solid\nfacet normal 0 0 1\nvertex 0 0 0\n",
       "line 3: expected 'outer loop'"},
      {"nofacets.stl", "solid x\nendsolid x\n", "no triangles"},
      {"bin_truncated.stl", truncated_bin, "truncated"},
      {"bin_nan.stl", nan_bin, "non-finite coordinate (binary STL)"},
      {"bin_huge.stl", huge_bin, "declares 4294967280 triangles"},
      {"bin_garbage.stl", garbage, "neither ASCII STL nor binary STL"},
      {"bin_zero.stl", binary_stl(TriSurface{}, "solid"), "no triangles"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write(c.name, c.content);
    expect_invalid([&] { read_stl(p); }, p, c.what);
  }
}

TEST(ReadStl, NanBinaryNamesByteOffset) {
  std::string d = binary_stl(unit_cube(), "binary");
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(d.data() + 84 + 12 + 4, &inf, 4);  // triangle 0, vertex 0, y
  const std::string p = write("bin_inf.stl", d);
  expect_invalid([&] { read_stl(p); }, p, "byte 100: triangle 0");
}

TEST(ReadOff, MalformedInputIsRefusedWithFileName) {
  struct Case {
    const char* name;
    const char* content;
    const char* what;
  };
  const Case cases[] = {
      {"empty.off", "", "empty file"},
      {"comments.off", "# only a comment\n\n", "no OFF header"},
      {"header.off", "PLY\n3 1 0\n", "line 1: expected an OFF header"},
      {"4off.off", "4OFF\n1 0 0\n0 0 0 0\n", "unsupported OFF variant"},
      {"binary.off", "OFF BINARY\n", "binary OFF is not supported"},
      {"nocounts.off", "OFF\n", "missing vertex and face counts"},
      {"onecount.off", "OFF\n3\n", "line 2: expected the counts"},
      {"badcount.off", "OFF\nthree 1 0\n", "line 2: bad vertex count"},
      {"negcount.off", "OFF\n-3 1 0\n", "line 2: bad vertex count"},
      {"hugecount.off", "OFF\n4000000000 1 0\n0 0 0\n", "more than a file of"},
      {"fewverts.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
       "line 4: unexpected end of file: expected 3 vertices, found 2"},
      {"twocoords.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
       "line 4: vertex 1: expected 3 coordinates"},
      {"word.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
       "line 4: vertex 1: expected a number, found 'x'"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 NaN 0\n3 0 1 2\n",
       "line 5: vertex 2: non-finite coordinate"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n",
       "line 5: vertex 2: non-finite"},
      {"fewfaces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "expected 2 faces, found 1"},
      {"extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n",
       "line 7: unexpected content after the last face"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "line 6: face 0: vertex index 3 out of range"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       "line 6: face 0: negative vertex index '-1'"},
      {"badindex.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
       "line 6: face 0: bad vertex index"},
      {"shortface.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
       "line 6: face 0: expected 3 vertex indices, found 2"},
      {"twogon.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "line 6: face 0 has 2 vertices"},
      {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no faces"},
      {"garbage.off", "\x01\x02\x03\xff\xfe", "line 1: expected an OFF header"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write(c.name, c.content);
    expect_invalid([&] { read_off(p); }, p, c.what);
  }
}

// ---- solid checks
// ------------------------------------------------------------

TEST(CheckSolid, CylinderIsOpen) {
  const std::string p = data("cylinder.off");
  TriSurface s = read_surface(p);
  const SurfaceReport r = check_solid(s);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.border_edges, 136u);
  EXPECT_NE(r.describe().find("open surface: 136 border edges"),
            std::string::npos)
      << r.describe();
  try {
    require_solid(s, p);
    ADD_FAILURE() << "open surface accepted";
  } catch (const TopologyError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(p + ": open surface: 136 border", 0),
              0u)
        << e.what();
  }
}

TEST(CheckSolid, BonesSelfIntersect) {
  const std::string p = data("bones.off");
  TriSurface s = read_surface(p);
  const auto t0 = std::chrono::steady_clock::now();
  const SurfaceReport r = check_solid(s);
  const double sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  std::printf("check_solid(bones.off): %.3f s, %s\n", sec,
              r.describe().c_str());
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.self_intersections, 0u);
  EXPECT_EQ(r.components, 26u);
  EXPECT_NE(r.describe().find("self-intersecting"), std::string::npos);
  EXPECT_NE(r.describe().find(std::to_string(r.self_intersections) +
                              " intersecting triangle pairs"),
            std::string::npos);
  EXPECT_THROW(require_solid(s, p), TopologyError);
  EXPECT_LT(sec, 5.0);
}

TEST(CheckSolid, FandiskTiming) {
  const TriSurface s = read_surface(data("fandisk.off"));
  const auto t0 = std::chrono::steady_clock::now();
  const SurfaceReport r = check_solid(s);
  const double sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  std::printf("check_solid(fandisk.off): %.3f s, %s\n", sec,
              r.describe().c_str());
  EXPECT_TRUE(r.ok());
  EXPECT_LT(sec, 5.0);
}

TEST(CheckSolid, InwardCubeIsFlipped) {
  TriSurface s = unit_cube();
  for (auto& t : s.triangles) std::swap(t[1], t[2]);
  const double v = signed_volume(s);
  const SurfaceReport r = require_solid(s, "cube");
  EXPECT_NEAR(r.volume, std::abs(v), 1e-12);
  EXPECT_GT(signed_volume(s), 0);
}

TEST(CheckSolid, MisorientedTriangleIsReportedAndRepaired) {
  TriSurface s = unit_cube();
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  const SurfaceReport r = check_solid(s);
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.describe().find("inconsistently oriented"), std::string::npos);
  const SurfaceReport q = require_solid(s, "cube");
  EXPECT_TRUE(q.ok());
  EXPECT_TRUE(check_solid(s).ok());
  EXPECT_NEAR(signed_volume(s), 8.0, 1e-12);
}

TEST(CheckSolid, CavityStaysInward) {
  // A cube of side 2 with a cube cavity of side 1: both shells given
  // outward; require_solid must turn the inner one inward.
  TriSurface outer = unit_cube(), inner = unit_cube();
  TriSurface s = outer;
  for (Point p : inner.points) s.points.push_back(0.25 * p);
  for (auto t : inner.triangles) {
    for (auto& v : t) v += 8;
    s.triangles.push_back(t);
  }
  const SurfaceReport r = require_solid(s, "hollow");
  EXPECT_EQ(r.components, 2u);
  EXPECT_NEAR(r.volume, 8.0 - 0.125, 1e-12);
}

TEST(CheckSolid, NonManifoldEdgeAndVertex) {
  // two tetrahedra sharing one edge: that edge has 4 triangles
  TriSurface s;
  s.points = {Point(0, 0, 0), Point(0, 0, 1),  Point(1, 0, 0),
              Point(0, 1, 0), Point(-1, 0, 0), Point(0, -1, 0)};
  auto tet = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c,
                 std::uint32_t d) {
    s.triangles.push_back({a, c, b});
    s.triangles.push_back({a, b, d});
    s.triangles.push_back({a, d, c});
    s.triangles.push_back({b, c, d});
  };
  tet(0, 2, 3, 1);
  tet(0, 4, 5, 1);
  SurfaceReport r = check_solid(s);
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_EQ(r.border_edges, 0u);
  EXPECT_NE(r.describe().find("non-manifold"), std::string::npos);
  // two tetrahedra sharing only a vertex: pinched
  s.points.push_back(Point(0, 0, -1));
  s.triangles.resize(4);
  tet(0, 4, 5, 6);
  r = check_solid(s);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_FALSE(r.ok());
  EXPECT_THROW(require_solid(s, "pinched"), TopologyError);
}

TEST(CheckSolid, DegenerateAndDuplicateTriangles) {
  TriSurface s = unit_cube();
  s.points.push_back(0.5 * (s.points[0] + s.points[1]));  // collinear
  s.triangles.push_back({0, 1, 8});
  s.triangles.push_back({0, 0, 1});
  SurfaceReport r = check_solid(s);
  EXPECT_EQ(r.degenerate_triangles, 2u);
  EXPECT_FALSE(r.ok());
  s = unit_cube();
  s.triangles.push_back(s.triangles[0]);
  r = check_solid(s);
  EXPECT_EQ(r.self_intersections, 1u);  // the duplicate with its original
  EXPECT_EQ(r.nonmanifold_edges, 3u);
}

TEST(CheckSolid, EmptyAndBadIndices) {
  TriSurface s;
  EXPECT_FALSE(check_solid(s).ok());
  EXPECT_EQ(check_solid(s).describe(), "empty surface: no triangles");
  EXPECT_THROW(require_solid(s, "empty"), TopologyError);
  s.points = {Point(0, 0, 0)};
  s.triangles = {{0, 1, 2}};
  EXPECT_THROW(check_solid(s), InvalidInput);
}

TEST(CheckSolid, InterpenetratingCubes) {
  TriSurface s = unit_cube();
  const TriSurface c = unit_cube();
  for (const Point& p : c.points) s.points.push_back(p + Point(1, 1, 1));
  for (auto t : c.triangles) {
    for (auto& v : t) v += 8;
    s.triangles.push_back(t);
  }
  const SurfaceReport r = check_solid(s);
  EXPECT_GT(r.self_intersections, 0u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_NE(r.describe().find("self-intersecting surface"), std::string::npos);
}

TEST(ReadSurface, TruncatedAndCorruptedFilesOnlyThrowInvalidInput) {
  // Prefixes and random byte flips of small valid files: the
  // readers either succeed or throw InvalidInput, never anything else.
  const std::string off = read_file_for_test(data("cube.off"));
  const std::string ascii = kTriStl;
  const std::string binary = binary_stl(unit_cube(), "solid cube");
  std::uint32_t seed = 12345;
  auto rnd = [&] { return seed = seed * 1664525u + 1013904223u; };
  std::size_t cases = 0, refused = 0;
  auto check = [&](const std::string& name, const std::string& content) {
    const std::string p = write(name, content);
    ++cases;
    try {
      read_surface(p);
    } catch (const InvalidInput& e) {
      ++refused;
      ASSERT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  for (const auto& [name, text] : {std::pair{std::string("f.off"), off},
                                   {std::string("f.stl"), ascii},
                                   {std::string("b.stl"), binary}}) {
    const std::size_t step = text.size() > 200 ? 13 : 1;
    for (std::size_t n = 0; n < text.size(); n += step)
      check(name, text.substr(0, n));
    for (int k = 0; k < 150; ++k) {
      std::string t = text;
      for (int j = 0; j < 3; ++j)
        t[rnd() % t.size()] = static_cast<char>(rnd() >> 24);
      check(name, t);
    }
  }
  EXPECT_GT(refused, cases / 4);
}
