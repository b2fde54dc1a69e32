#include "surface/remesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "core/error.h"

using namespace tthex;

namespace {

TriSurface solid(const std::string& f) {
  TriSurface s = read_surface(std::string(TTHEX_DATA_DIR) + "/" + f);
  require_solid(s, f);
  return s;
}

// How many of the surface's vertices lie at p (to 1e-12).
int vertices_at(const TriSurface& s, const Point& p) {
  int n = 0;
  for (const Point& q : s.points) n += (q - p).norm() < 1e-12;
  return n;
}

// The smallest angle of any triangle of s, in degrees.
double smallest_angle_deg(const TriSurface& s) {
  double a = 180;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) {
      const Point u = s.points[t[(k + 1) % 3]] - s.points[t[k]];
      const Point w = s.points[t[(k + 2) % 3]] - s.points[t[k]];
      const double c = std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0);
      a = std::min(a, std::acos(c) * 180 / std::numbers::pi);
    }
  return a;
}

// The vertices where 3 or more creases meet.
std::vector<Point> crease_corners(const TriSurface& s, double angle_deg) {
  std::map<std::uint32_t, int> degree;
  for (const auto& [u, v] : crease_edges(s, angle_deg)) {
    ++degree[u];
    ++degree[v];
  }
  std::vector<Point> out;
  for (const auto& [v, d] : degree)
    if (d >= 3) out.push_back(s.points[v]);
  return out;
}

}  // namespace

TEST(Remesh, CubeKeepsItsTwelveEdgesAndEightCorners) {
  const TriSurface in = solid("cube.off");
  RemeshReport r;
  const TriSurface out = remesh_surface(in, {}, &r);
  EXPECT_EQ(r.feature_edges, 12u);
  EXPECT_EQ(r.corners, 8u);
  EXPECT_EQ(r.patches, 6u);
  EXPECT_GT(out.triangles.size(), 12u * 20);
  EXPECT_TRUE(check_solid(out).ok());
  for (const Point& c : in.points)
    EXPECT_EQ(vertices_at(out, c), 1) << c.transpose();
  const SurfaceFidelity f = compare_surfaces(in, out);
  EXPECT_EQ(f.feature_edges, 12u);
  EXPECT_EQ(f.feature_edges_kept, 12u);
  EXPECT_LT(f.hausdorff_rel, 1e-9);  // planar faces: every vertex on them
  EXPECT_NEAR(signed_volume(out), 8.0, 1e-9);
  // the triangles are near-equilateral, at the cap diagonal / 30
  const double l = std::sqrt(12.0) / 30;
  EXPECT_NEAR(r.mean_edge, l, 0.25 * l);
}

TEST(Remesh, FandiskStaysASolidCloseToTheInput) {
  const TriSurface in = solid("fandisk.off");
  RemeshReport r;
  const TriSurface out = remesh_surface(in, {}, &r);
  EXPECT_TRUE(check_solid(out).ok()) << check_solid(out).describe();
  const SurfaceFidelity f = compare_surfaces(in, out);
  EXPECT_LE(f.hausdorff_rel, 1e-3);
  EXPECT_LE(std::abs(f.volume_change_rel), 5e-3);
  EXPECT_GT(f.feature_edges, 500u);
  EXPECT_GE(f.feature_edges_kept, f.feature_edges * 99 / 100);
  const std::vector<Point> corners = crease_corners(in, 35);
  EXPECT_GE(corners.size(), 10u);
  for (const Point& p : corners)
    EXPECT_EQ(vertices_at(out, p), 1) << p.transpose();
  // graded: the patches do not all get the same length
  EXPECT_LT(r.min_length, 0.5 * r.max_length);
}

// part1's corners where a 37-degree chamfer meets two faces: CGAL 5.5's own
// relaxation ignored the fixed-vertex map and slid them off the solid
// (Hausdorff 3.7e-3 of the diagonal, and 6 pairs of crossing triangles
// that the repair then removed). Now each stays an exact vertex, nothing
// crosses, and the surface stays within the 1e-3 bound.
TEST(Remesh, Part1KeepsItsCornersAndNeedsNoRepair) {
  const TriSurface in = solid("part1.stl");
  RemeshReport r;
  const TriSurface out = remesh_surface(in, {}, &r);
  EXPECT_EQ(r.crossings_repaired, 0u);
  const SurfaceReport c = check_solid(out);
  EXPECT_TRUE(c.ok()) << c.describe();
  const std::vector<Point> corners = crease_corners(in, 35);
  EXPECT_EQ(corners.size(), 6u);
  for (const Point& p : corners)
    EXPECT_EQ(vertices_at(out, p), 1) << p.transpose();
  const SurfaceFidelity f = compare_surfaces(in, out);
  EXPECT_EQ(f.feature_edges_kept, f.feature_edges);
  EXPECT_LE(std::abs(f.volume_change_rel), 1e-3);
  EXPECT_LE(f.hausdorff_rel, 1e-3);
}

// The Delaunay flips after the passes: CGAL's passes leave the joint a
// triangle of 8.9 deg (a triangle angle t at a fixed vertex caps the hex
// there at sin t); flipped, the smallest is 17.3 deg, with the corners,
// the creases and the distance kept.
TEST(Remesh, JointHasNoSliverAfterTheFlips) {
  const TriSurface in = solid("joint.off");
  RemeshReport r;
  const TriSurface out = remesh_surface(in, {}, &r);
  EXPECT_GT(r.edges_flipped, 0u);
  EXPECT_GE(smallest_angle_deg(out), 15.0);
  EXPECT_NEAR(r.min_angle_deg, smallest_angle_deg(out), 1e-9);
  EXPECT_TRUE(check_solid(out).ok());
  for (const Point& p : crease_corners(in, 35))
    EXPECT_EQ(vertices_at(out, p), 1) << p.transpose();
  const SurfaceFidelity f = compare_surfaces(in, out);
  EXPECT_EQ(f.feature_edges_kept, f.feature_edges);
  EXPECT_LE(f.hausdorff_rel, 1e-3);
}

// The repair after the passes, which no sample needs since the relaxation
// holds the corners: a fold made by pushing one vertex of the remeshed
// cube's top face past its neighbours, within the face's plane (its
// triangles then overlap theirs), is found and refilled into a solid on the
// cube's faces.
TEST(Remesh, RepairRefillsAFoldIntoASolid) {
  const TriSurface in = solid("cube.off");
  TriSurface s = remesh_surface(in);
  const double top = 1.0;  // data/cube.off spans [-1, 1]^3
  std::size_t v = s.points.size();
  for (std::size_t i = 0; i < s.points.size() && v == s.points.size(); ++i)
    if (s.points[i].z() == top && s.points[i].head<2>().norm() < 0.3) v = i;
  ASSERT_LT(v, s.points.size());
  Point nbr = s.points[v];
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] == v) nbr = s.points[t[(k + 1) % 3]];
  s.points[v] += 2.5 * (nbr - s.points[v]);
  ASSERT_FALSE(check_solid(s).ok());
  EXPECT_GT(detail::repair_crossings(s, bbox_diagonal(s)), 0u);
  const SurfaceReport c = check_solid(s);
  EXPECT_TRUE(c.ok()) << c.describe();
  const SurfaceFidelity f = compare_surfaces(in, s);
  EXPECT_LE(f.hausdorff_rel, 1e-3);
  EXPECT_NEAR(signed_volume(s), 8.0, 1e-6);
}

TEST(Remesh, RefusesBadOptionsAndTooManyTriangles) {
  const TriSurface in = solid("cube.off");
  EXPECT_THROW(remesh_surface(in, {.feature_angle_deg = 0}), InvalidInput);
  EXPECT_THROW(remesh_surface(in, {.feature_angle_deg = 180}), InvalidInput);
  EXPECT_THROW(remesh_surface(in, {.grading = 0.5}), InvalidInput);
  EXPECT_THROW(remesh_surface(in, {.max_edge = 1e-3}),
               InvalidInput);  // ~1e7 triangles
  EXPECT_THROW(remesh_surface(TriSurface{}), InvalidInput);
}

TEST(Remesh, HexBoundaryTriangles) {
  HexMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.add_node(Point(i ^ j, j, k));
  // VTK order: (0,0) (1,0) (1,1) (0,1) at z = 0, then at z = 1
  m.add_hex({NodeId(0u), NodeId(1u), NodeId(2u), NodeId(3u), NodeId(4u),
             NodeId(5u), NodeId(6u), NodeId(7u)});
  m.build_adjacency();
  const TriSurface s = boundary_triangles(m);
  EXPECT_EQ(s.triangles.size(), 12u);
  EXPECT_EQ(s.points.size(), 8u);
  EXPECT_TRUE(check_solid(s).ok());
  EXPECT_NEAR(signed_volume(s), 1.0, 1e-12);
}
