// tthex -- numeric primitives of the hex Jacobian kernels
// (core/hex_jacobian.cpp) and the quality metrics
// (hexmesh/quality/metrics.cpp). Private: not installed. Both use the same
// inline formulas, so the scaled Jacobian of hex_quality() equals the batch
// kernel's to the bit.
#pragma once

#include "core/hex_geometry.h"
#include "core/hex_jacobian.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

namespace tthex::detail {

using V = Point;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// std::fmin/fmax semantics (a NaN argument yields the other one), inlined:
// without -ffast-math GCC calls libm for them.
inline double vmin(double a, double b) {
  if (a != a) return b;
  if (b != b) return a;
  return a < b ? a : b;
}
inline double vmax(double a, double b) {
  if (a != a) return b;
  if (b != b) return a;
  return a > b ? a : b;
}

// x^(-1/3) for x > 0 without a division: bit-level estimate (constant
// 0x553EF0FF289DD796), then 4 Newton steps r <- r (4 - x r^3) / 3; relative
// error <= ~1e-15 over [1e-300, 1e300] (checked against std::cbrt).
inline double inv_cbrt_pos(double x) {
  if (!(x >= 1e-300 && x <= 1e300)) return 1.0 / std::cbrt(x);
  std::uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  i = 0x553EF0FF289DD796ull - i / 3;
  double r;
  std::memcpy(&r, &i, sizeof r);
  for (int k = 0; k < 4; ++k) r = r * (4.0 - x * (r * r * r)) * (1.0 / 3.0);
  return r;
}

// Verdict's closing clamp of most metrics.
inline double clamp_v(double v) {
  if (v > 0) return vmin(v, kVerdictMax);
  return vmax(v, -kVerdictMax);
}
// Verdict's fix_range (tet metrics): NaN -> +1e30, then clamp.
inline double fix_range(double v) {
  if (std::isnan(v)) return kVerdictMax;
  return std::clamp(v, -kVerdictMax, kVerdictMax);
}
// NaN -> repl.
inline double fix_nan(double v, double repl = kVerdictMax) {
  return std::isnan(v) ? repl : v;
}
// Scaled Jacobian terms are kept as det |det| / p (= (det / sqrt p)^2 with
// det's sign, monotone in det / sqrt p), so minima need no square root per
// corner; unsquare() turns the minimum back into det / sqrt p.
inline double unsquare(double s) {
  return s < 0 ? -std::sqrt(-s) : std::sqrt(s);
}
inline double safe_ratio(double n, double d) {
  if (std::fabs(n) <= kVerdictMax && std::fabs(d) >= kVerdictMin) return n / d;
  return kVerdictMax;
}
inline double triple(const V& a, const V& b, const V& c) {
  return a.dot(b.cross(c));
}
// min/max that propagate NaN (for the thesis's det J values)
inline double nan_min(double a, double b) { return (a <= b || a != a) ? a : b; }

// Verdict's corner frames: at corner i the edge vectors to kNbr[i][0..2].
constexpr int kNbr[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                            {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

// Edges (Verdict's make_hex_edges order) and diagonals.
constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                               {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
constexpr int kDiag[4][2] = {{0, 6}, {2, 4}, {1, 7}, {3, 5}};

// Principal axes at the centre (Verdict's calc_hex_efg 1, 2, 3); the
// trilinear Jacobian at the centroid is [e1 e2 e3] / 8.
struct Efg {
  V e1, e2, e3;
};
inline Efg principal_axes(const HexPoints& x) {
  return {(x[1] + x[2] + x[5] + x[6]) - (x[0] + x[3] + x[4] + x[7]),
          (x[2] + x[3] + x[6] + x[7]) - (x[0] + x[1] + x[4] + x[5]),
          (x[4] + x[5] + x[6] + x[7]) - (x[0] + x[1] + x[2] + x[3])};
}

// det J of the trilinear map at the 8 Gauss points (+-1/sqrt3)^3, in
// kCornerRst order, via the edge-difference form of the Jacobian. The
// derivative along r depends on (s, t) only, so each of the 4 values of each
// column serves 2 Gauss points: 12 columns computed, not 24, each with the
// expression the point-by-point loop used (the same bits).
inline void gauss_dets(const HexPoints& x, double out[8]) {
  // x-edges (0,1) (3,2) (4,5) (7,6); y-edges (0,3) (1,2) (4,7) (5,6);
  // z-edges (0,4) (1,5) (3,7) (2,6)
  const V ex[4] = {x[1] - x[0], x[2] - x[3], x[5] - x[4], x[6] - x[7]};
  const V ey[4] = {x[3] - x[0], x[2] - x[1], x[7] - x[4], x[6] - x[5]};
  const V ez[4] = {x[4] - x[0], x[5] - x[1], x[7] - x[3], x[6] - x[2]};
  const double g = 1.0 / std::sqrt(3.0);
  // w0[i] = 1 + r at the Gauss point with sign i of r (i = 0: -, 1: +),
  // w1[i] = 1 - r
  const double w0[2] = {1 - g, 1 + g}, w1[2] = {2 - w0[0], 2 - w0[1]};
  // columns scaled by 8 (1/8 folded into the determinant below); dr[j][k]
  // at sign j of s and k of t, ds[i][k] at r, t, dt[i][j] at r, s
  V dr[2][2], ds[2][2], dt[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      dr[i][j] = ex[0] * (w1[i] * w1[j]) + ex[1] * (w0[i] * w1[j]) +
                 ex[2] * (w1[i] * w0[j]) + ex[3] * (w0[i] * w0[j]);
      ds[i][j] = ey[0] * (w1[i] * w1[j]) + ey[1] * (w0[i] * w1[j]) +
                 ey[2] * (w1[i] * w0[j]) + ey[3] * (w0[i] * w0[j]);
      dt[i][j] = ez[0] * (w1[i] * w1[j]) + ez[1] * (w0[i] * w1[j]) +
                 ez[2] * (w1[i] * w0[j]) + ez[3] * (w0[i] * w0[j]);
    }
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    const int r = c[0] > 0, s = c[1] > 0, t = c[2] > 0;
    out[a] = triple(dr[s][t], ds[r][t], dt[r][s]) * (1.0 / 512.0);
  }
}

// The quality report's smallest det J (is_inverted()'s test): dc, det J at
// the centroid (det3 of the principal axes / 512), and at the 8 Gauss
// points; a NaN propagates.
inline double min_detj_reported(const HexPoints& x, double dc) {
  double m = dc;
  double gd[8];
  gauss_dets(x, gd);
  for (double d : gd)
    if (!(d >= m)) m = d;
  return m;
}

// Per-corner quantities shared by several Verdict metrics.
struct Frame {
  V a, b, c;
  double det, la, lb, lc;
};
// Explicit component formulas, the same as sj_term's (so the scaled
// Jacobian from hex_quality() equals the batch kernel's to the bit).
inline double sq3(const V& v) {
  return (v.x() * v.x() + v.y() * v.y()) + v.z() * v.z();
}
inline double det3(const V& a, const V& b, const V& c) {
  const double kx = b.y() * c.z() - b.z() * c.y();
  const double ky = b.z() * c.x() - b.x() * c.z();
  const double kz = b.x() * c.y() - b.y() * c.x();
  return (a.x() * kx + a.y() * ky) + a.z() * kz;
}

// The scaled Jacobian of a batch of kSjLanes hexes, structure of arrays
// x[corner][coord][lane] (core/hex_jacobian.cpp; built for AVX2 too).
constexpr int kSjLanes = 8;
void sj_batch(const double (&x)[8][3][kSjLanes], double (&out)[kSjLanes]);

}  // namespace tthex::detail
