// Size zones (issue 17): the distance to a near: patch, the target edge
// length the zones set, and the tets-added estimate against closed forms.
#include "core/error.h"
#include "tetmesh/patch_distance.h"
#include "tetmesh/tetrahedralize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

namespace tthex {
namespace {

// The unit square [0, 1]^2 at z = 0, two triangles.
TriSurface square() {
  TriSurface s;
  s.points = {Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(0, 1, 0)};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

TEST(PatchDistance, ExactOnASquare) {
  const PatchDistance d(square());
  EXPECT_NEAR(d(Point(0.5, 0.5, 0)), 0, 1e-15);
  EXPECT_NEAR(d(Point(0.3, 0.6, -2)), 2, 1e-14);  // above the inside
  EXPECT_NEAR(d(Point(2, 0.5, 0)), 1, 1e-14);     // beside an edge
  EXPECT_NEAR(d(Point(-3, -4, 0)), 5, 1e-14);     // beyond a corner
  EXPECT_NEAR(d(Point(2, 2, 1)), std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(d.area(), 1, 1e-15);
  EXPECT_EQ(d.lo(), Point(0, 0, 0));
  EXPECT_EQ(d.hi(), Point(1, 1, 0));
}

TEST(PatchDistance, RefusesAPatchWithoutArea) {
  TriSurface s;
  s.points = {Point(0, 0, 0), Point(1, 0, 0), Point(2, 0, 0)};
  s.triangles = {{0, 1, 2}};
  EXPECT_THROW(PatchDistance{s}, InvalidInput);
}

TEST(SizeZones, NearZoneFromAFile) {
  const std::string path = ::testing::TempDir() + "/square_patch.off";
  std::ofstream(path) << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n"
                         "3 0 2 3\n";
  TetOptions opt;
  opt.edge_size = 1;
  opt.grading = 1.5;
  opt.zones.push_back(parse_size_zone("near:" + path + ":0.1"));
  const SizeZone& z = opt.zones[0];
  EXPECT_EQ(z.size, 0.1);
  EXPECT_TRUE(z.contains(Point(0.5, 0.5, 0.09)));
  EXPECT_FALSE(z.contains(Point(0.5, 0.5, 0.11)));
  // H + (G - 1) d, capped by the edge size
  EXPECT_NEAR(target_edge_size(opt, Point(0.5, 0.5, 0.4)), 0.1 + 0.5 * 0.4,
              1e-14);
  EXPECT_EQ(target_edge_size(opt, Point(0.5, 0.5, 5)), 1.0);
  std::remove(path.c_str());
  EXPECT_THROW(parse_size_zone("near:" + path + ":0.1"), InvalidInput);
  EXPECT_THROW(parse_size_zone("near:" + path + ":-1"), InvalidInput);
  EXPECT_THROW(parse_size_zone("near::0.1"), InvalidInput);
}

// Inside (winding number), touching, containing and missing the cube
// [-1, 1]^3; the cavity between the cross's arms is no part of it.
TEST(SizeZones, ReachesTheSolid) {
  const TriSurface cube =
      read_surface(std::string(TTHEX_DATA_DIR) + "/cube.off");
  const PatchDistance d(cube);
  EXPECT_TRUE(
      zone_reaches_solid(parse_size_zone("sphere:0,0,0,0.1:0.1"), cube, d));
  EXPECT_TRUE(
      zone_reaches_solid(parse_size_zone("sphere:1.5,0,0,0.6:0.1"), cube, d));
  EXPECT_TRUE(
      zone_reaches_solid(parse_size_zone("box:-5,-5,-5,5,5,5:0.1"), cube, d));
  EXPECT_FALSE(
      zone_reaches_solid(parse_size_zone("sphere:1.5,0,0,0.4:0.1"), cube, d));
  const TriSurface cross =
      read_surface(std::string(TTHEX_DATA_DIR) + "/cross.off");
  const PatchDistance dc(cross);
  EXPECT_FALSE(zone_reaches_solid(parse_size_zone("sphere:0.4,0.4,0,0.05:0.02"),
                                  cross, dc));
  EXPECT_TRUE(zone_reaches_solid(parse_size_zone("sphere:0.4,0,0,0.05:0.02"),
                                 cross, dc));
}

// A sphere zone's added tets against the integral done by hand: the zone's
// ball at density c/H^3 plus the shells out to where h reaches `far`.
TEST(SizeZones, EstimateMatchesTheClosedForm) {
  TetOptions opt;
  opt.grading = 1.5;
  opt.zones.push_back(parse_size_zone("sphere:0,0,0,1:0.1"));
  const double far = 1.1, k = 3.5, c = k / edge_volume_bound(1);
  const double g = 0.5, H = 0.1, R = 1, D = (far - H) / g;
  // integral of 4 pi (R + d)^2 (c / (H + g d)^3 - c / far^3), d in [0, D]
  double shells = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double d = (i + 0.5) * D / n, h = H + g * d;
    shells += 4 * std::numbers::pi * (R + d) * (R + d) *
              (c / (h * h * h) - c / (far * far * far)) * D / n;
  }
  const double ball =
      4.0 / 3 * std::numbers::pi * (c / (H * H * H) - c / (far * far * far));
  const double est = zone_tets_estimate(opt, far, 100, k);
  EXPECT_NEAR(est, ball + shells, 1e-3 * (ball + shells));
  // a zone no finer than the far size adds nothing
  EXPECT_EQ(zone_tets_estimate(opt, 0.1, 100, k), 0);
}

}  // namespace
}  // namespace tthex
