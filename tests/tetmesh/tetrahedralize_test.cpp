#include "tetmesh/tetrahedralize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <string>

#include "core/error.h"
#include "core/predicates.h"
#include "surface/surface.h"
#include "tetmesh/mesh3.h"
#include "tetmesh/validate.h"

using namespace tthex;

namespace {

std::string data(const std::string& f) {
  return std::string(TTHEX_DATA_DIR) + "/" + f;
}

TriSurface solid(const std::string& f) {
  TriSurface s = read_surface(data(f));
  require_solid(s, f);
  return s;
}

// Every tet strictly positive (exact predicate) and every node used.
void expect_valid(const TetMesh& m) {
  std::vector<char> used(m.num_nodes(), 0);
  std::size_t bad = 0;
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    const auto& c = m.tet(TetId(t));
    for (NodeId v : c) {
      ASSERT_LT(v.idx(), m.num_nodes());
      used[v.idx()] = 1;
    }
    if (orient3d(m.point(c[0]), m.point(c[1]), m.point(c[2]), m.point(c[3])) <=
        0)
      ++bad;
    if (!(m.volume(TetId(t)) > 0)) ++bad;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
}

}  // namespace

TEST(TetgenSwitches, FromOptions) {
  EXPECT_EQ(tetgen_switches({}), "pzq1.2O2Q");
  TetOptions o;
  o.max_volume = 0.001;
  o.min_dihedral = 15;
  o.radius_edge = 1.5;
  o.optimize_level = 5;
  o.verbose = true;
  EXPECT_EQ(tetgen_switches(o), "pzq1.5/15a0.001O5V");
  TetOptions h;
  h.radius_edge = 0;
  h.edge_size = 1;  // a = 2.5 / (6 sqrt 2): 2.5 regular tets of edge 1
  const std::string sw = tetgen_switches(h);
  EXPECT_EQ(sw.rfind("pza0.29462782549439", 0), 0u) << sw;
  TetOptions tiny;
  tiny.max_volume = 1e-12;  // fixed notation, never "1e-12" ('e' is a switch)
  EXPECT_EQ(tetgen_switches(tiny), "pzq1.2a0.000000000001O2Q");
}

// TetGen's -S budget: the joint's kept triangles make TetGen add 5,140
// points at -q1.2 (22,900 tets); a budget of 1,000 stops it short of its
// bounds, and the run is refused, naming the surface's smallest angle; a
// budget it does not reach changes nothing.
TEST(Tetrahedralize, PointBudget) {
  const TriSurface s = solid("joint.off");
  TetOptions o;
  o.max_added_points = 1000;
  EXPECT_EQ(tetgen_switches(o), "pzq1.2S1000O2Q");
  try {
    (void)tetrahedralize(s, o);
    ADD_FAILURE() << "no LimitExceeded";
  } catch (const LimitExceeded& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("budget of 1000 points"), std::string::npos) << what;
    EXPECT_NE(what.find("smallest angle"), std::string::npos) << what;
  }
  const TetMesh free_run = tetrahedralize(s, {});
  o.max_added_points = 100000;
  const TetMesh bounded = tetrahedralize(s, o);
  EXPECT_EQ(bounded.num_tets(), free_run.num_tets());
  EXPECT_EQ(bounded.num_nodes(), free_run.num_nodes());
  expect_valid(bounded);
  // a time limit TetGen cannot meet stops it (the joint takes it ~0.2 s)
  TetOptions t;
  t.time_limit_seconds = 0.005;
  EXPECT_THROW((void)tetrahedralize(s, t), LimitExceeded);
  t.time_limit_seconds = -1;
  EXPECT_THROW((void)tetrahedralize(s, t), InvalidInput);
}

// An OFF's polygons are TetGen's facets: the double torus's fan-split
// polygons (needles of 0.08 deg) made TetGen add 498k points; its polygons
// take a few thousand, for the same volume (the polygons are planar to
// 4e-7 of the diagonal). A surface whose triangles no longer are the
// polygons' fan gets the triangles: with a budget of 20,000 points, which
// the fan needs far more than, that run is refused.
TEST(Tetrahedralize, OffPolygonsAreFacets) {
  const TriSurface s = solid("double-torus-example.off");
  ASSERT_FALSE(s.polygons.empty());
  TetOptions o;
  o.max_added_points = 20000;
  const TetMesh m = tetrahedralize(s, o);
  expect_valid(m);
  EXPECT_LT(m.num_nodes(), 10000u);
  EXPECT_NEAR(m.total_volume(), std::abs(signed_volume(s)),
              1e-6 * std::abs(signed_volume(s)));
  TriSurface changed = s;
  changed.polygons.pop_back();
  EXPECT_THROW((void)tetrahedralize(changed, o), LimitExceeded);
  changed = s;  // the same count of triangles, but not the polygons' fan
  std::swap(changed.triangles[0], changed.triangles[5]);
  EXPECT_THROW((void)tetrahedralize(changed, o), LimitExceeded);
}

struct TetCase {
  const char* file;
  double radius_edge;  // TetGen -q (0: no quality refinement)
  bool exact;          // volume kept to 1e-9 relative
};

class TetSample : public ::testing::TestWithParam<TetCase> {};

TEST_P(TetSample, PositiveTetsFillTheSolid) {
  const TetCase c = GetParam();
  const TriSurface s = solid(c.file);
  const SurfaceReport r = check_solid(s);
  const double v = signed_volume(s);
  TetOptions o;
  o.radius_edge = c.radius_edge;
  const TetMesh m = tetrahedralize(s, o);
  ASSERT_GT(m.num_tets(), 0u);
  expect_valid(m);
  EXPECT_GE(m.num_nodes(), r.vertices);
  // TetGen keeps every input point and splits input triangles only with
  // points on them, so on most samples the volumes agree to rounding
  // (1e-9 relative would catch a lost or doubled tet of any size).
  // But TetGen merges adjacent input triangles that are coplanar within its
  // tolerance (-T, 1e-8) into one facet and re-triangulates it, which
  // changes the enclosed volume of nearly-flat regions (fandisk: 7e-8
  // relative, the fan-split non-planar quads of the double torus: 5e-7).
  // For those the change is bounded by area x diagonal x tolerance; we
  // allow 1e-7 (measured: at most 3.6e-8).
  double tol = 1e-9 * v;
  if (!c.exact) {
    Eigen::AlignedBox3d box;
    for (const Point& p : s.points) box.extend(p);
    tol += 1e-7 * r.area * box.diagonal().norm();
  }
  EXPECT_NEAR(m.total_volume(), v, tol) << c.file;
}

INSTANTIATE_TEST_SUITE_P(
    Data, TetSample,
    ::testing::Values(
        TetCase{"cube.off", 1.2, true}, TetCase{"joint.off", 1.2, true},
        TetCase{"joint.off", 0, false}, TetCase{"cross.off", 1.2, true},
        TetCase{"hinge.stl", 1.2, true}, TetCase{"hinge.stl", 0, false},
        TetCase{"part1.stl", 1.2, true}, TetCase{"fandisk.off", 1.2, false},
        TetCase{"fandisk.off", 0, false},
        // -q1.2 on its fan-split non-planar polygons makes
        // ~5M points: no quality refinement here
        TetCase{"double-torus-example.off", 0, false}),
    [](const auto& info) {
      std::string n = info.param.file;
      n = n.substr(0, n.find('.'));
      std::replace(n.begin(), n.end(), '-', '_');
      return n + (info.param.radius_edge > 0 ? "_q" : "_noq");
    });

TEST(Tetrahedralize, MaxVolumeIsRespected) {
  const TriSurface s = solid("cube.off");  // volume 8
  TetOptions o;
  o.max_volume = 0.01;
  const TetMesh m = tetrahedralize(s, o);
  expect_valid(m);
  double vmax = 0;
  for (std::size_t t = 0; t < m.num_tets(); ++t)
    vmax = std::max(vmax, m.volume(TetId(t)));
  EXPECT_LE(vmax, o.max_volume * (1 + 1e-9));
  EXPECT_GE(m.num_tets(), 800u);
  EXPECT_NEAR(m.total_volume(), 8.0, 1e-9);
}

TEST(Tetrahedralize, ReportsTheSwitchesOfTheRunKept) {
  const TriSurface s = solid("cube.off");
  TetOptions o;
  TetgenReport rep;
  (void)tetrahedralize(s, o, &rep);
  EXPECT_EQ(rep.switches, tetgen_switches(o));  // no bound: one run
  o.max_volume = 0.01;
  const TetMesh m = tetrahedralize(s, o, &rep);
  const std::string& sw = rep.switches;
  EXPECT_EQ(sw, tetgen_switches(o));
  // with a bound, the few tets that TetGen's optimisation grew past it are
  // bisected, so the run keeps the bound asked for (only if that failed
  // would it mesh again without -O): the switches name the run kept
  const std::size_t at = sw.find('a');
  ASSERT_NE(at, std::string::npos) << sw;
  EXPECT_EQ(sw.substr(0, at), "pzq1.2") << sw;
  const double a = std::stod(sw.substr(at + 1));
  EXPECT_LE(a, o.max_volume) << sw;
  for (std::size_t t = 0; t < m.num_tets(); ++t)
    ASSERT_LE(m.volume(TetId(t)), o.max_volume * (1 + 1e-9)) << sw;
}

// At -a1.5e-5 TetGen's -O grows some of the joint's tets past the bound
// (the largest to 1.4 times it). They are bisected: one TetGen run, the
// bound asked for, every tet under it, the solid's volume; meshing again
// under a smaller bound, as before, took 3 runs and made 165,445 tets
// instead of about 87,000.
TEST(Tetrahedralize, OversizedTetsAreBisectedNotRemeshed) {
  const TriSurface s = solid("joint.off");
  TetOptions o;
  o.max_volume = 1.5e-5;
  TetgenReport rep;
  const TetMesh m = tetrahedralize(s, o, &rep);
  expect_valid(m);
  EXPECT_EQ(rep.switches, tetgen_switches(o));
  EXPECT_GT(rep.oversized, 0u);
  EXPECT_GE(rep.bisected_edges, rep.oversized / 2);
  for (std::size_t t = 0; t < m.num_tets(); ++t)
    ASSERT_LE(m.volume(TetId(t)), o.max_volume) << t;
  EXPECT_LT(m.num_tets(), 100000u);
  EXPECT_NEAR(m.total_volume(), std::abs(signed_volume(s)),
              1e-9 * std::abs(signed_volume(s)));
}

TEST(Tetrahedralize, EdgeSizeSetsVolumeBound) {
  const TriSurface s = solid("joint.off");
  TetOptions o;
  o.edge_size = 0.05;
  const TetMesh m = tetrahedralize(s, o);
  const double a = 2.5 * std::pow(0.05, 3) / (6 * std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(edge_volume_bound(0.05), a);
  EXPECT_DOUBLE_EQ(bound_edge_size(a), 0.05);
  for (std::size_t t = 0; t < m.num_tets(); ++t)
    ASSERT_LE(m.volume(TetId(t)), a * (1 + 1e-9));
  EXPECT_GT(m.num_tets(), tetrahedralize(s).num_tets());
}

// The calibration's point: asked for edge h, the tets' mean edge is about
// h (it was 0.6-0.7 h with the bound at one regular tet's volume).
TEST(Tetrahedralize, EdgeSizeIsTheMeanEdge) {
  const TriSurface s = solid("cube.off");  // [-1, 1]^3
  for (const double h : {0.12, 0.2}) {
    TetOptions o;
    o.edge_size = h;
    const TetMesh m = tetrahedralize(s, o);
    const auto edges = tet_edges(m);
    double sum = 0;
    for (const auto& [u, v] : edges) sum += (m.point(u) - m.point(v)).norm();
    const double mean = sum / static_cast<double>(edges.size());
    EXPECT_GT(mean, 0.85 * h) << "h " << h;
    EXPECT_LT(mean, 1.15 * h) << "h " << h;
  }
}

// The tets' faces on one tet only, each as its sorted node triple.
static std::vector<std::array<std::size_t, 3>> boundary_triples(
    const TetMesh& m) {
  std::map<std::array<std::size_t, 3>, int> seen;
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    const auto& c = m.tet(TetId(t));
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::size_t, 3> f{};
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != skip) f[k++] = c[i].idx();
      std::sort(f.begin(), f.end());
      ++seen[f];
    }
  }
  std::vector<std::array<std::size_t, 3>> out;
  for (const auto& [f, n] : seen)
    if (n == 1) out.push_back(f);
  return out;
}

// The largest node of the tets' boundary.
static std::size_t largest_boundary_node(const TetMesh& m) {
  std::size_t mx = 0;
  for (const auto& f : boundary_triples(m)) mx = std::max(mx, f[2]);
  return mx;
}

// Without splits (TetGen's -Y) the quality refinement may add interior
// points only: the tets' boundary has the joint's 446 triangles on its own
// 221 points (TetGen numbers the input's points first; it may still flip
// an edge between two coplanar triangles). With splits it does not (22,900
// tets refined to the needles).
TEST(Tetrahedralize, UnsplitBoundaryIsTheInputTriangulation) {
  const TriSurface s = solid("joint.off");
  TetOptions o;
  o.split_boundary = false;
  EXPECT_EQ(tetgen_switches(o).substr(0, 4), "pzYq");
  const TetMesh m = tetrahedralize(s, o);
  expect_valid(m);
  EXPECT_EQ(boundary_triples(m).size(), s.triangles.size());
  EXPECT_EQ(largest_boundary_node(m), s.points.size() - 1);
  EXPECT_NEAR(m.total_volume(), signed_volume(s), 1e-12 * signed_volume(s));
  o.split_boundary = true;
  const TetMesh split = tetrahedralize(s, o);
  EXPECT_GT(boundary_triples(split).size(), 2 * s.triangles.size());
  EXPECT_GE(largest_boundary_node(split), s.points.size());
}

TEST(Tetrahedralize, NoQualityMeshingKeepsInputPoints) {
  const TriSurface s = solid("cube.off");
  TetOptions o;
  o.radius_edge = 0;
  const TetMesh m = tetrahedralize(s, o);
  expect_valid(m);
  EXPECT_EQ(m.num_nodes(), 8u);
  EXPECT_NEAR(m.total_volume(), 8.0, 1e-12);
  for (int mat : m.materials()) EXPECT_EQ(mat, 0);
}

TEST(Tetrahedralize, UnusedPointsAreNotInserted) {
  TriSurface s = solid("cube.off");
  s.points.push_back(Point(0, 0, 0));  // inside, used by no triangle
  TetOptions o;
  o.radius_edge = 0;
  EXPECT_EQ(tetrahedralize(s, o).num_nodes(), 8u);
}

TEST(Tetrahedralize, SelfIntersectingInputIsBackendError) {
  // bones.off without require_solid(): TetGen finds the intersections.
  const TriSurface s = read_surface(data("bones.off"));
  try {
    tetrahedralize(s);
    ADD_FAILURE() << "no exception";
  } catch (const BackendError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("TetGen"), std::string::npos) << msg;
    // libtet 1.5 segfaults while cleaning up after detecting the
    // intersection (or reports code 3, "intersects itself")
    EXPECT_NE(msg.find("failed"), std::string::npos) << msg;
    std::printf("bones.off: %s\n", msg.c_str());
  }
}

TEST(Tetrahedralize, InterpenetratingCubesAreBackendError) {
  TriSurface s = read_surface(data("cube.off"));
  const std::size_t n = s.points.size();
  const auto tris = s.triangles;
  for (std::size_t i = 0; i < n; ++i)
    s.points.push_back(s.points[i] + Point(0.5, 0.3, 0.2));
  for (auto t : tris) {
    for (auto& v : t) v += static_cast<std::uint32_t>(n);
    s.triangles.push_back(t);
  }
  EXPECT_THROW(tetrahedralize(s), BackendError);
}

TEST(Tetrahedralize, DegenerateInputIsBackendError) {
  // a flat "solid": two coplanar triangles back to back. libtet 1.5 fails
  // an assert (abort) on it; the child process takes the blow.
  TriSurface flat;
  flat.points = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0),
                 Point(1, 1, 0)};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  try {
    tetrahedralize(flat);
    ADD_FAILURE() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("TetGen (-pz"), std::string::npos)
        << e.what();
  }
  // a feature far below TetGen's tolerance (libtet segfaults on it)
  TriSurface tiny = read_surface(data("cube.off"));
  tiny.points.push_back(tiny.points[0] + Point(0, 0, 1e-13));
  tiny.triangles[0][0] = 8;
  EXPECT_THROW(tetrahedralize(tiny), BackendError);
}

TEST(Tetrahedralize, OpenSurfaceIsBackendError) {
  TriSurface s = read_surface(data("cube.off"));
  s.triangles.pop_back();
  try {
    tetrahedralize(s);
    ADD_FAILURE() << "no exception";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("no tetrahedra"), std::string::npos)
        << e.what();
  }
}

TEST(Tetrahedralize, RepeatedVertexTriangleIsIgnoredByTetGen) {
  TriSurface s = read_surface(data("cube.off"));
  s.triangles.push_back({0, 0, 1});
  const TetMesh m = tetrahedralize(s);
  expect_valid(m);
  EXPECT_NEAR(m.total_volume(), 8.0, 1e-12);
}

TEST(Tetrahedralize, QuietUnlessVerbose) {
  const TriSurface s = solid("joint.off");
  testing::internal::CaptureStdout();
  tetrahedralize(s);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

TEST(Tetrahedralize, BadArgumentsAreInvalidInput) {
  EXPECT_THROW(tetrahedralize(TriSurface{}), InvalidInput);
  TriSurface bad = read_surface(data("cube.off"));
  bad.triangles[0][0] = 99;
  EXPECT_THROW(tetrahedralize(bad), InvalidInput);
  bad = read_surface(data("cube.off"));
  bad.points[0].x() = std::nan("");
  EXPECT_THROW(tetrahedralize(bad), InvalidInput);
  const TriSurface cube = read_surface(data("cube.off"));
  TetOptions o;
  o.radius_edge = 0.5;
  EXPECT_THROW(tetrahedralize(cube, o), InvalidInput);
  o = {};
  o.max_volume = -1;
  EXPECT_THROW(tetrahedralize(cube, o), InvalidInput);
  o = {};
  o.optimize_level = 11;
  EXPECT_THROW(tetrahedralize(cube, o), InvalidInput);
  for (double a : {-1.0, 60.0, 70.5, 180.0, 200.0, std::nan("")}) {
    o = {};
    o.max_dihedral = a;
    EXPECT_THROW(tetrahedralize(cube, o), InvalidInput) << a;
  }
}

// The largest dihedral angle of a tet, in degrees.
double max_dihedral_deg(const TetMesh& m, TetId t) {
  const auto& c = m.tet(t);
  double worst = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      // the edge ij and the two other vertices k, l
      int k = 0;
      while (k == i || k == j) ++k;
      int l = 6 - i - j - k;
      const Point a = m.point(c[i]), b = m.point(c[j]);
      const Point e = (b - a).normalized();
      Point u = m.point(c[k]) - a, w = m.point(c[l]) - a;
      u -= u.dot(e) * e;
      w -= w.dot(e) * e;
      const double cosang = u.normalized().dot(w.normalized());
      worst = std::max(worst, std::acos(std::clamp(cosang, -1.0, 1.0)) * 180 /
                                  3.14159265358979323846);
    }
  return worst;
}

// TetGen's optimisation towards a smaller largest dihedral angle (-o/120)
// leaves fewer tets with a large one, valid and filling the same solid.
TEST(Tetrahedralize, MaxDihedralTargetRemovesLargeAngles) {
  const TriSurface s = solid("joint.off");
  TetOptions o;
  o.max_dihedral = 120;
  EXPECT_EQ(tetgen_switches(o), "pzq1.2O2o/120Q");
  const TetMesh def = tetrahedralize(s);
  const TetMesh opt = tetrahedralize(s, o);
  expect_valid(opt);
  EXPECT_NEAR(opt.total_volume(), def.total_volume(),
              1e-9 * def.total_volume());
  auto over = [](const TetMesh& m, double deg) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < m.num_tets(); ++t)
      n += max_dihedral_deg(m, TetId(t)) > deg;
    return n;
  };
  const std::size_t d150 = over(def, 150), o150 = over(opt, 150);
  std::printf(
      "  tets with a dihedral angle > 150 deg: %zu of %zu (TetGen's "
      "target), %zu of %zu (120)\n",
      d150, def.num_tets(), o150, opt.num_tets());
  EXPECT_GT(d150, 0u);
  EXPECT_LE(o150 * 20, d150);
}

// CGAL Mesh_3: the cube's creases are protected, so its faces stay planar
// and the volume is the cube's; a zone refines where it is.
TEST(Mesh3, CubeKeepsItsVolumeAndEveryTetPositive) {
  const TriSurface s = solid("cube.off");
  TetOptions o;
  o.edge_size = 0.4;
  Mesh3Report r;
  const TetMesh m = mesh3_tetrahedralize(s, o, {}, &r);
  expect_valid(m);
  EXPECT_GT(m.num_tets(), 100u);
  EXPECT_NEAR(m.total_volume(), 8.0, 8e-3);
  EXPECT_DOUBLE_EQ(r.edge_size, 0.4);
  EXPECT_GT(r.min_dihedral_deg, 5.0);
  // every node inside the cube (or on it, to rounding)
  for (std::size_t v = 0; v < m.num_nodes(); ++v)
    for (int k = 0; k < 3; ++k)
      EXPECT_LE(std::abs(m.point(NodeId(v))[k]), 1 + 1e-9);
  // the same mesh again (the random generator is reseeded per run)
  const TetMesh again = mesh3_tetrahedralize(s, o);
  ASSERT_EQ(again.num_tets(), m.num_tets());
  EXPECT_EQ(again.points(), m.points());
  // a finer zone in one corner: more tets, all of the extra ones there
  TetOptions z = o;
  z.zones.push_back(parse_size_zone("sphere:1,1,1,0.5:0.1"));
  const TetMesh fine = mesh3_tetrahedralize(s, z);
  expect_valid(fine);
  EXPECT_GT(fine.num_tets(), 2 * m.num_tets());
  std::size_t near = 0;
  for (std::size_t t = 0; t < fine.num_tets(); ++t) {
    Point c = Point::Zero();
    for (NodeId v : fine.tet(TetId(t))) c += 0.25 * fine.point(v);
    near += (c - Point(1, 1, 1)).norm() < 1.0;
  }
  EXPECT_GT(near, fine.num_tets() / 2);
}

// The cheese (genus 133) at Mesh_3's default size: its walls are thinner
// than the size. Whatever Mesh_3 makes of them must be a manifold solid or
// refused with what was wrong, never diced. In the Release and the
// sanitizer builds its cells meet at edges and vertices alone (one flat cell
// stands alone) and the run is refused; a Mesh_3 that made a manifold mesh
// of it would have that mesh checked as such.
TEST(Mesh3, NonManifoldTetsAreRefused) {
  const TriSurface s = solid("cheese.off");
  Mesh3Options o;
  o.perturb_seconds = 0;  // the refinement alone makes them
  o.exude_seconds = 0;
  try {
    const TetMesh m = mesh3_tetrahedralize(s, {}, o);
    const TetProblems p = check_tet_mesh(m);
    EXPECT_TRUE(p.nonmanifold_nodes.empty() && p.nonmanifold_edges.empty() &&
                p.overshared_faces.empty())
        << "non-manifold tets passed: " << p.describe();
    std::printf("Mesh_3 made a manifold mesh of the cheese here\n");
  } catch (const BackendError& e) {
    const std::regex want(
        ".*not a manifold solid \\([1-9][0-9]* non-manifold nodes, "
        "[1-9][0-9]* non-manifold edges, 0 faces in more than 2 tets, "
        "[1-9][0-9]* face-connected parts\\) at edge size 0.00791.*");
    EXPECT_TRUE(std::regex_match(std::string(e.what()), want)) << e.what();
    std::printf("refused: %s\n", e.what());
  }
}

TEST(Mesh3, BadOptionsAreInvalidInput) {
  const TriSurface s = solid("cube.off");
  Mesh3Options bad;
  bad.radius_edge = 1.5;  // Mesh_3 terminates only above 2
  EXPECT_THROW(mesh3_tetrahedralize(s, {}, bad), InvalidInput);
  bad = {};
  bad.facet_angle = 40;
  EXPECT_THROW(mesh3_tetrahedralize(s, {}, bad), InvalidInput);
  bad = {};
  bad.feature_angle_deg = 0;
  EXPECT_THROW(mesh3_tetrahedralize(s, {}, bad), InvalidInput);
  EXPECT_THROW(mesh3_tetrahedralize(TriSurface{}, {}), InvalidInput);
}
