// Quality metrics: Verdict's own reference elements, thesis metrics by hand,
// degenerate input, mesh-level evaluation.
#include "hexmesh/quality/report.h"

#include "core/hex_geometry.h"
#include "core/hex_jacobian_detail.h"

#include "fixtures.h"
#include "hexmesh/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <vector>

namespace tthex {
namespace {

constexpr double kTol = 1e-8;
constexpr double kMax = kVerdictMax;

HexPoints make_hex(const double c[8][3]) {
  HexPoints x;
  for (int i = 0; i < 8; ++i) x[i] = Point(c[i][0], c[i][1], c[i][2]);
  return x;
}

HexPoints unit_cube() {
  const double c[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  return make_hex(c);
}

void expect_all_finite(const HexQuality& q) {
  for (std::size_t k = 0; k < kHexMetricCount; ++k) {
    const double v = q.*kHexMetricFields[k];
    EXPECT_FALSE(std::isnan(v)) << kHexMetricNames[k];
    EXPECT_LE(std::fabs(v), kMax) << kHexMetricNames[k];
  }
}

// Verdict unittests/verdict.test.cpp, TEST(verdict, hex_test1):
// "hex_test1_regression" with its expected values.
TEST(HexQualityVerdict, RegressionHex) {
  const double c[8][3] = {{-.2, -.7, -.3}, {-.7, .4, -.6}, {-.5, .5, .3},
                          {-.3, -.5, .5},  {.5, -.8, -.2}, {.4, .4, -.6},
                          {.2, .5, .2},    {.5, -.3, .8}};
  const HexQuality q = hex_quality(make_hex(c));
  EXPECT_NEAR(q.skew, 0.24588970374, kTol);
  EXPECT_NEAR(q.taper, 0.17845765256, kTol);
  EXPECT_NEAR(q.volume, 0.81566666667, kTol);
  EXPECT_NEAR(q.stretch, 0.62097029970, kTol);
  EXPECT_NEAR(q.diagonal, 0.68962192988, kTol);
  EXPECT_NEAR(q.condition, 1.2730598257, kTol);
  EXPECT_NEAR(q.max_aspect_frobenius, 1.2730598257, kTol);
  EXPECT_NEAR(q.jacobian, 0.477, kTol);
  EXPECT_NEAR(q.shear, 0.77784951012, kTol);
  EXPECT_NEAR(q.shape, 0.78978528102, kTol);
  EXPECT_NEAR(q.distortion, 0.58479771148, kTol);
  EXPECT_NEAR(q.oddy, 2.0988338297, kTol);
  EXPECT_NEAR(q.edge_ratio, 1.7944358445, kTol);
  // not in Verdict's test; vtkMeshQuality (VTK 9.1) on this hex
  EXPECT_NEAR(q.scaled_jacobian, 0.7778495101180594, 1e-12);
  EXPECT_NEAR(hex_scaled_jacobian(make_hex(c)), q.scaled_jacobian, 1e-15);
  EXPECT_NEAR(q.volume, trilinear_volume(make_hex(c)), 1e-14);
}

// TEST(verdict, hex_test2_perfect_cube)
// hex_min_detj_reported() is the report's inverted test, bit for bit, also
// at the edge of validity, where the two summations of det J (quality's and
// min_detj_centroid_gauss()) can disagree in sign: a cube whose corner 6 is
// pushed towards corner 0 by theta, around the theta where det J first
// reaches 0.
TEST(HexQualityVerdict, ReportedDetJMatchesIsInverted) {
  const auto twisted = [](double theta) {
    HexPoints x = unit_cube();
    x[6] = x[6] - theta * Point(1, 1.1, 0.9);
    return x;
  };
  double lo = 0, hi = 1.5;  // valid at 0, inverted at 1.5
  ASSERT_GT(min_detj_centroid_gauss(twisted(lo)), 0);
  ASSERT_LE(min_detj_centroid_gauss(twisted(hi)), 0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (min_detj_centroid_gauss(twisted(mid)) > 0 ? lo : hi) = mid;
  }
  int disagree = 0;
  double theta = lo;
  for (int k = 0; k < 400; ++k) theta = std::nextafter(theta, 0.0);
  for (int k = 0; k < 800; ++k, theta = std::nextafter(theta, 4.0)) {
    const HexPoints x = twisted(theta);
    const double d = hex_min_detj_reported(x);
    EXPECT_EQ(is_inverted(hex_quality(x)), !(d > 0)) << "theta " << theta;
    if ((d > 0) != (min_detj_centroid_gauss(x) > 0)) ++disagree;
  }
  std::printf("near theta* = %.17g the two summations disagree on %d of 800\n",
              lo, disagree);
}

// gauss_dets() computes each Jacobian column once per pair of Gauss points
// that share it. Its values must be the point-by-point formula's to the bit
// (the report's inverted count and the smoother's check depend on their
// signs near 0), and the trilinear map's det J from its shape functions
// within rounding.
TEST(HexQualityVerdict, GaussDetsAreThePointByPointFormula) {
  const auto pointwise = [](const HexPoints& x, int a) {
    const Point ex[4] = {x[1] - x[0], x[2] - x[3], x[5] - x[4], x[6] - x[7]};
    const Point ey[4] = {x[3] - x[0], x[2] - x[1], x[7] - x[4], x[6] - x[5]};
    const Point ez[4] = {x[4] - x[0], x[5] - x[1], x[7] - x[3], x[6] - x[2]};
    const double g = 1.0 / std::sqrt(3.0);
    const auto& c = ref::kCornerRst[a];
    const double r0 = c[0] < 0 ? 1 - g : 1 + g, r1 = 2 - r0;
    const double s0 = c[1] < 0 ? 1 - g : 1 + g, s1 = 2 - s0;
    const double t0 = c[2] < 0 ? 1 - g : 1 + g, t1 = 2 - t0;
    const Point dr = ex[0] * (s1 * t1) + ex[1] * (s0 * t1) + ex[2] * (s1 * t0) +
                     ex[3] * (s0 * t0);
    const Point ds = ey[0] * (r1 * t1) + ey[1] * (r0 * t1) + ey[2] * (r1 * t0) +
                     ey[3] * (r0 * t0);
    const Point dt = ez[0] * (r1 * s1) + ez[1] * (r0 * s1) + ez[2] * (r1 * s0) +
                     ez[3] * (r0 * s0);
    return dr.dot(ds.cross(dt)) * (1.0 / 512.0);
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  int negative = 0;
  for (int n = 0; n < 2000; ++n) {
    HexPoints x = unit_cube();
    for (Point& p : x) p += Point(u(rng), u(rng), u(rng)) * (n % 2 ? 2.0 : 0.2);
    double d[8];
    detail::gauss_dets(x, d);
    const double g = 1.0 / std::sqrt(3.0);
    for (int a = 0; a < 8; ++a) {
      ASSERT_EQ(d[a], pointwise(x, a)) << "hex " << n << " point " << a;
      const auto& c = ref::kCornerRst[a];
      // the trilinear map's own Jacobian, from its shape functions
      EXPECT_NEAR(
          d[a],
          trilinear_jacobian(x, c[0] * g, c[1] * g, c[2] * g).determinant(),
          1e-12);
      negative += d[a] < 0;
    }
  }
  EXPECT_GT(negative, 0);  // the large jitter reaches the sign change too
}

TEST(HexQualityVerdict, UnitCube) {
  const HexQuality q = hex_quality(unit_cube());
  EXPECT_NEAR(q.skew, 0, kTol);
  EXPECT_NEAR(q.taper, 0, kTol);
  EXPECT_NEAR(q.volume, 1, kTol);
  EXPECT_NEAR(q.stretch, 1, kTol);
  EXPECT_NEAR(q.diagonal, 1, kTol);
  EXPECT_NEAR(q.condition, 1, kTol);
  EXPECT_NEAR(q.jacobian, 1, kTol);
  EXPECT_NEAR(q.scaled_jacobian, 1, kTol);
  EXPECT_NEAR(q.shear, 1, kTol);
  EXPECT_NEAR(q.shape, 1, kTol);
  EXPECT_NEAR(q.distortion, 1, kTol);
  EXPECT_NEAR(q.oddy, 0, kTol);
  EXPECT_NEAR(q.edge_ratio, 1, kTol);
  // thesis metrics, [-1,1]^3 parameters
  EXPECT_NEAR(q.detj_centroid, 0.125, 1e-15);
  EXPECT_NEAR(q.detj_gauss_min, 0.125, 1e-15);
  EXPECT_NEAR(q.detj_corner_min, 0.125, 1e-15);
  EXPECT_NEAR(q.kk_aspect_ratio_max, 1, 1e-15);
  EXPECT_NEAR(q.kk_skew_min_deg, 90, 1e-12);
  EXPECT_NEAR(q.kk_skew_max_deg, 90, 1e-12);
  EXPECT_NEAR(q.dp, 1, 1e-15);
  EXPECT_FALSE(is_inverted(q));
}

// TEST(verdict, hex_test3_flat)
TEST(HexQualityVerdict, FlatHex) {
  const double c[8][3] = {{0, 0, 0},     {1, 0, 0},     {1, 1, 0},
                          {0, 1, 0},     {0.1, 0.1, 0}, {0.9, 0.1, 0},
                          {0.9, 0.9, 0}, {0.1, 0.9, 0}};
  const HexQuality q = hex_quality(make_hex(c));
  EXPECT_EQ(q.skew, kMax);
  EXPECT_EQ(q.taper, kMax);
  EXPECT_NEAR(q.volume, 0, kTol);
  EXPECT_NEAR(q.stretch, 0.19245008973, kTol);
  EXPECT_NEAR(q.diagonal, 1, kTol);
  EXPECT_EQ(q.condition, kMax);
  EXPECT_NEAR(q.jacobian, 0, kTol);
  EXPECT_EQ(q.shear, 0);
  EXPECT_EQ(q.shape, 0);
  EXPECT_EQ(q.distortion, kMax);
  EXPECT_EQ(q.oddy, kMax);
  EXPECT_NEAR(q.edge_ratio, 1.0 / std::sqrt(0.02), kTol);
  EXPECT_TRUE(is_inverted(q));
  EXPECT_LE(q.dp, 0);
  expect_all_finite(q);
}

// TEST(verdict, hex_test4_inside_out)
TEST(HexQualityVerdict, InsideOutCube) {
  const double c[8][3] = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                          {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const HexQuality q = hex_quality(make_hex(c));
  EXPECT_NEAR(q.skew, 0, kTol);
  EXPECT_NEAR(q.taper, 0, kTol);
  EXPECT_NEAR(q.volume, -1, kTol);
  EXPECT_NEAR(q.stretch, 1, kTol);
  EXPECT_NEAR(q.diagonal, 1, kTol);
  EXPECT_EQ(q.condition, kMax);
  EXPECT_NEAR(q.jacobian, -1, kTol);
  EXPECT_EQ(q.shear, 0);
  EXPECT_EQ(q.shape, 0);
  EXPECT_NEAR(q.distortion, 1, kTol);
  EXPECT_EQ(q.oddy, kMax);
  EXPECT_NEAR(q.edge_ratio, 1, kTol);
  EXPECT_NEAR(q.scaled_jacobian, -1, kTol);
  EXPECT_TRUE(is_inverted(q));
  EXPECT_EQ(q.dp, -kMax);  // centroid det J <= 0
}

// Verdict TEST(verdict, tet_test1) and tet_test2_singular.
TEST(TetQualityVerdict, ReferenceTets) {
  const TetQuality q = tet_quality(Point(-5, -5, -5), Point(-5, 5, -5),
                                   Point(-5, -5, 5), Point(5, -5, -5));
  EXPECT_NEAR(q.volume, 166.66666667, 1e-7);
  EXPECT_NEAR(q.aspect_ratio, 1.3660254038, kTol);
  EXPECT_NEAR(q.radius_ratio, 1.3660254038, kTol);
  EXPECT_NEAR(q.min_dihedral_deg, 54.735610317, kTol);
  // sqrt2 * det / max corner edge-length product = sqrt2 * 1000 / 2000
  EXPECT_NEAR(q.scaled_jacobian, std::sqrt(0.5), 1e-12);

  const TetQuality z = tet_quality(Point(0, 0, 0), Point(0, 0, 0),
                                   Point(0, 0, 0), Point(0, 0, 0));
  EXPECT_EQ(z.volume, 0);
  EXPECT_EQ(z.aspect_ratio, kMax);
  EXPECT_EQ(z.radius_ratio, kMax);
  EXPECT_EQ(z.min_dihedral_deg, kMax);
  EXPECT_EQ(z.scaled_jacobian, kMax);

  // regular tet: scaled Jacobian 1, aspect and radius ratio 1
  const TetQuality r = tet_quality(Point(0, 0, 0), Point(0, 1, 1),
                                   Point(1, 0, 1), Point(1, 1, 0));
  EXPECT_NEAR(std::fabs(r.scaled_jacobian), 1, 1e-12);
  EXPECT_NEAR(r.aspect_ratio, 1, 1e-12);
  EXPECT_NEAR(r.radius_ratio, 1, 1e-12);
  EXPECT_NEAR(r.min_dihedral_deg, std::acos(1.0 / 3) * 180 / std::numbers::pi,
              1e-10);
}

// Unit cube with its top face sheared by a in x: g = J^T J at the centroid
// has g11 = g22 = 1/4, g33 = (1 + a^2)/4, g13 = a/4.
TEST(HexQualityThesis, KerlickKlopferShearedHex) {
  for (double a : {0.25, 1.0, 2.0}) {
    HexPoints x = unit_cube();
    for (int i = 4; i < 8; ++i) x[i].x() += a;
    const HexQuality q = hex_quality(x);
    EXPECT_NEAR(q.kk_aspect_ratio_max, std::sqrt(1 + a * a), 1e-14);
    const double th =
        std::acos(a / std::sqrt(1 + a * a)) * 180 / std::numbers::pi;
    EXPECT_NEAR(q.kk_skew_min_deg, th, 1e-11);
    EXPECT_NEAR(q.kk_skew_max_deg, 90, 1e-11);
    EXPECT_NEAR(q.detj_centroid, 0.125, 1e-15);
    EXPECT_NEAR(q.detj_gauss_min, 0.125, 1e-15);
    EXPECT_NEAR(q.detj_corner_min, 0.125, 1e-15);
    EXPECT_NEAR(q.dp, 1, 1e-14);  // a parallelepiped
    EXPECT_NEAR(q.scaled_jacobian, 1 / std::sqrt(1 + a * a), 1e-14);
    EXPECT_NEAR(q.volume, 1, 1e-14);
  }
  // a = 1 sits exactly on the thesis's skew tolerance (45 deg); beyond it
  // the hex is outside
  HexPoints x = unit_cube();
  for (int i = 4; i < 8; ++i) x[i].x() += 1.5;
  EXPECT_LT(hex_quality(x).kk_skew_min_deg,
            hex_acceptable_range("kk_skew_min_deg")->lo);
  EXPECT_TRUE(outside_thesis_skew(hex_quality(x)));
  for (int i = 4; i < 8; ++i) x[i].x() -= 1.25;  // a = 0.25
  EXPECT_FALSE(outside_thesis_skew(hex_quality(x)));
}

// The thesis's aspect-ratio tolerance is open at its upper end: a box of
// 1 x 1 x L has KK aspect ratio L, outside from L = the bound on.
TEST(HexQualityThesis, AspectToleranceFromTheRangeTable) {
  const double hi = hex_acceptable_range("kk_aspect_ratio_max")->hi;
  for (double len : {1.0, 2.0, hi, 3.0}) {
    HexPoints x = unit_cube();
    for (int i = 4; i < 8; ++i) x[i].z() = len;
    const HexQuality q = hex_quality(x);
    EXPECT_NEAR(q.kk_aspect_ratio_max, len, 1e-14);
    EXPECT_EQ(outside_thesis_aspect(q), len >= hi) << len;
    EXPECT_FALSE(outside_thesis_skew(q)) << len;
  }
}

// Top face shrunk by k about the axis: det J at the centroid (1+k)^2/32, at
// the top corners k^2/8, so DP = 4k^2/(1+k)^2.
TEST(HexQualityThesis, TaperedHexDistortionParameter) {
  for (double k : {0.9, 0.5, 0.2}) {
    HexPoints x = unit_cube();
    for (int i = 4; i < 8; ++i) {
      x[i].x() = 0.5 + k * (x[i].x() - 0.5);
      x[i].y() = 0.5 + k * (x[i].y() - 0.5);
    }
    const HexQuality q = hex_quality(x);
    EXPECT_NEAR(q.detj_centroid, (1 + k) * (1 + k) / 32, 1e-15);
    EXPECT_NEAR(q.detj_corner_min, k * k / 8, 1e-15);
    EXPECT_NEAR(q.dp, 4 * k * k / ((1 + k) * (1 + k)), 1e-14);
    EXPECT_NEAR(q.volume, (1 + k + k * k) / 3, 1e-14);  // frustum
    EXPECT_NEAR(q.kk_aspect_ratio_max, 2 / (1 + k), 1e-14);
  }
}

TEST(HexQualityThesis, InvertedMatchesCoreCheck) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  int inverted = 0;
  for (int n = 0; n < 2000; ++n) {
    HexPoints x = unit_cube();
    for (auto& p : x) p += Point(u(rng), u(rng), u(rng));
    const HexQuality q = hex_quality(x);
    const bool core = !(min_detj_centroid_gauss(x) > 0);
    EXPECT_EQ(is_inverted(q), core);
    inverted += core;
    EXPECT_NEAR(q.volume, trilinear_volume(x), 1e-13);
    EXPECT_NEAR(q.detj_centroid, trilinear_jacobian(x, 0, 0, 0).determinant(),
                1e-15);
    EXPECT_EQ(hex_scaled_jacobian(x), q.scaled_jacobian);
    expect_all_finite(q);
  }
  EXPECT_GT(inverted, 0);  // the sample reaches inverted hexes
}

// The batch entry points give, lane for lane, the single-hex results bit for
// bit: random, flat, degenerate and non-finite hexes, every batch remainder.
TEST(HexQualityBatch, BitIdenticalToSingleHex) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::uniform_int_distribution<int> kind(0, 9), corner(0, 7);
  std::vector<HexPoints> xs;
  for (int n = 0; n < 3000; ++n) {
    HexPoints x = unit_cube();
    for (auto& p : x) p += Point(u(rng), u(rng), u(rng));
    switch (kind(rng)) {
      case 0:
        x[corner(rng)] = x[corner(rng)];
        break;  // coincident corners
      case 1:
        for (auto& p : x) p.z() = 0;
        break;  // flat
      case 2:
        for (auto& p : x) p *= 1e-200;
        break;  // tiny
      case 3:
        for (auto& p : x) p *= 1e200;
        break;  // huge
      case 4:
        x[corner(rng)].x() = std::numeric_limits<double>::quiet_NaN();
        break;
      case 5:
        x[corner(rng)].y() = std::numeric_limits<double>::infinity();
        break;
      case 6:
        x.fill(Point(1, 2, 3));
        break;  // a point
      case 7:
        x[corner(rng)].z() = -0.0;
        break;
      default:
        break;
    }
    xs.push_back(x);
  }
  auto same = [](double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  };
  for (std::size_t len : {std::size_t(1), std::size_t(3), std::size_t(8),
                          std::size_t(13), xs.size()}) {
    const std::span<const HexPoints> in(xs.data(), len);
    std::vector<double> sj(len), dj(len);
    hex_scaled_jacobians(in, sj);
    hex_min_detj_centroid_gauss(in, dj);
    for (std::size_t i = 0; i < len; ++i) {
      EXPECT_TRUE(same(sj[i], hex_scaled_jacobian(xs[i]))) << i;
      EXPECT_TRUE(same(dj[i], min_detj_centroid_gauss(xs[i]))) << i;
    }
  }
}

TEST(HexQualityDegenerate, DefinedAndFinite) {
  // all corners coincident
  HexPoints p;
  p.fill(Point(1, 2, 3));
  HexQuality q = hex_quality(p);
  expect_all_finite(q);
  EXPECT_EQ(q.scaled_jacobian, kMax);  // Verdict: zero-length edge
  EXPECT_EQ(q.edge_ratio, kMax);
  EXPECT_EQ(q.volume, 0);
  EXPECT_TRUE(is_inverted(q));
  EXPECT_EQ(q.kk_aspect_ratio_max, kMax);
  EXPECT_EQ(q.dp, -kMax);

  // a face collapsed to an edge (wedge-shaped hex)
  HexPoints w = unit_cube();
  w[7] = w[4];
  w[6] = w[5];
  q = hex_quality(w);
  expect_all_finite(q);
  EXPECT_EQ(q.scaled_jacobian, kMax);
  EXPECT_EQ(q.shear, 0);
  EXPECT_NEAR(q.volume, 0.5, 1e-14);

  // NaN and infinite coordinates
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    for (int corner : {0, 5}) {
      HexPoints n = unit_cube();
      n[corner].y() = bad;
      q = hex_quality(n);
      expect_all_finite(q);
      EXPECT_TRUE(is_inverted(q)) << bad;
      const double s = hex_scaled_jacobian(n);
      EXPECT_FALSE(std::isnan(s));
    }
  }
  const TetQuality t = tet_quality(Point(0, 0, 0), Point(1, 0, 0),
                                   Point(std::nan(""), 0, 0), Point(0, 0, 1));
  for (std::size_t k = 0; k < kTetMetricCount; ++k)
    EXPECT_FALSE(std::isnan(t.*kTetMetricFields[k])) << kTetMetricNames[k];
  // flat tet
  const TetQuality f = tet_quality(Point(0, 0, 0), Point(1, 0, 0),
                                   Point(0, 1, 0), Point(0.5, 0.5, 0));
  EXPECT_EQ(f.volume, 0);
  EXPECT_EQ(f.aspect_ratio, kMax);
  EXPECT_EQ(f.radius_ratio, kMax);
  EXPECT_EQ(f.scaled_jacobian, 0);
}

HexMesh jittered_grid(int n, unsigned seed) {
  HexMesh m = box_mesh(n, n, n, n, n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    m.set_point(NodeId(v), m.point(NodeId(v)) + Point(u(rng), u(rng), u(rng)));
  return m;
}

TEST(MeshQuality, ThreadsGiveIdenticalResults) {
  const HexMesh m = jittered_grid(24, 3);  // 13824 hexes
  const auto one = compute_quality(m, {.threads = 1});
  for (unsigned t : {2u, 3u, 0u}) {
    const auto many = compute_quality(m, {.threads = t});
    ASSERT_EQ(one.size(), many.size());
    EXPECT_EQ(
        std::memcmp(one.data(), many.data(), one.size() * sizeof(HexQuality)),
        0)
        << t;
  }
  // the visitor gives each row once, with compute_quality()'s metrics
  for (unsigned t : {1u, 2u}) {
    std::vector<HexQuality> seen(one.size());
    std::vector<int> visits(one.size(), 0);
    for_each_hex_quality(m, {.threads = t},
                         [&](std::size_t i, const HexQuality& h) {
                           seen[i] = h;
                           ++visits[i];  // rows are distinct: no race
                         });
    EXPECT_EQ(std::count(visits.begin(), visits.end(), 1),
              static_cast<std::ptrdiff_t>(one.size()));
    EXPECT_EQ(
        std::memcmp(one.data(), seen.data(), one.size() * sizeof(HexQuality)),
        0)
        << t;
  }
  const auto sj1 = compute_scaled_jacobian(m, {.threads = 1});
  const auto sj4 = compute_scaled_jacobian(m, {.threads = 4});
  ASSERT_EQ(sj1.size(), one.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(sj1[i], one[i].scaled_jacobian);
    EXPECT_EQ(sj4[i], sj1[i]);
  }
}

TEST(MeshQuality, SkipsDeadCellsAndSummarizes) {
  HexMesh m = box_mesh(3, 3, 3, 6, 6, 6);
  m.remove_cell(CellId(4));
  const auto q = compute_quality(m);
  ASSERT_EQ(q.size(), 26u);
  for (const auto& e : q) EXPECT_NEAR(e.volume, 8, 1e-12);
  const QualitySummary s = summarize(m, q);
  EXPECT_EQ(s.elements, 26u);
  EXPECT_EQ(s.inverted, 0u);
  EXPECT_EQ(s.dp_nonpositive, 0u);
  ASSERT_EQ(s.metrics.size(), kHexMetricCount);
  for (const auto& ms : s.metrics) {
    if (ms.has_range) {
      EXPECT_EQ(ms.outside, 0u) << ms.name;
    }
  }
  ASSERT_EQ(s.worst.size(), 10u);
  for (const auto& w : s.worst)
    EXPECT_NE(w.id, 5);             // dead cell 4 (id 5) is not reported
  EXPECT_GE(s.worst.back().id, 1);  // ids count from 1
  EXPECT_NEAR(s.worst[0].centroid.z(), 1, 1e-12);
  EXPECT_FALSE(format_summary(s).empty());
  EXPECT_FALSE(format_histograms(s).empty());
  const std::string svg = histogram_svg(s, "grid");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("scaled_jacobian"), std::string::npos);
  const auto fields = quality_cell_fields(q);
  ASSERT_EQ(fields.size(), kHexMetricCount);
  EXPECT_EQ(fields[2].name, "scaled_jacobian");
  EXPECT_EQ(fields[2].values.size(), 26u);
}

TEST(MeshQuality, SummaryCountsBadElements) {
  HexMesh m = box_mesh(2, 1, 1, 2, 1, 1);
  // invert cell 1 by pushing a node through
  m.set_point(NodeId(2), Point(-0.5, 0, 0.2));
  const auto q = compute_quality(m);
  const QualitySummary s = summarize(m, q);
  EXPECT_GE(s.inverted, 1u);
  EXPECT_GE(s.dp_nonpositive, 1u);
  EXPECT_EQ(s.worst.front().scaled_jacobian,
            std::min(q[0].scaled_jacobian, q[1].scaled_jacobian));
  for (const auto& ms : s.metrics) {
    EXPECT_FALSE(std::isnan(ms.mean)) << ms.name;
  }
}

TEST(MeshQuality, TetMesh) {
  const TetMesh t = test::cube_tets();
  const auto q = compute_quality(t);
  ASSERT_EQ(q.size(), 6u);
  double v = 0;
  for (const auto& e : q) {
    EXPECT_GT(e.volume, 0);
    v += e.volume;
  }
  EXPECT_NEAR(v, 1, 1e-14);
  const QualitySummary s = summarize(t, q);
  EXPECT_TRUE(s.tets);
  EXPECT_EQ(s.inverted, 0u);
  EXPECT_EQ(s.worst.size(), 6u);
}

}  // namespace
}  // namespace tthex
