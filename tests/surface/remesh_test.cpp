#include "surface/remesh.h"

#include <gtest/gtest.h>

#include <cmath>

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
  // graded: the patches do not all get the same length
  EXPECT_LT(r.min_length, 0.5 * r.max_length);
}

// CGAL's remeshing leaves 6 pairs of crossing triangles on part1 (it was
// refused for them); the repair removes them, and the result is a solid
// with every crease, the volume kept. (Its Hausdorff distance, 3.7e-3 of
// the diagonal, is the remeshing's own: it does not change with the
// repair's envelope, docs/meshing.md.)
TEST(Remesh, Part1CrossingsRepairedIntoASolid) {
  const TriSurface in = solid("part1.stl");
  RemeshReport r;
  const TriSurface out = remesh_surface(in, {}, &r);
  EXPECT_GT(r.crossings_repaired, 0u);
  const SurfaceReport c = check_solid(out);
  EXPECT_TRUE(c.ok()) << c.describe();
  const SurfaceFidelity f = compare_surfaces(in, out);
  EXPECT_EQ(f.feature_edges_kept, f.feature_edges);
  EXPECT_LE(std::abs(f.volume_change_rel), 1e-3);
  EXPECT_LE(f.hausdorff_rel, 5e-3);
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
