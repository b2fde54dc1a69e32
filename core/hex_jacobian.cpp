// tthex -- the hex Jacobian kernels: Verdict's scaled Jacobian and the
// thesis's det J at the centroid and Gauss points, one hex at a time or
// vectorized over batches of hexes, each lane bit-identical to the scalar call.
#include "core/hex_jacobian.h"

#include "core/hex_jacobian_detail.h"

#include <cassert>

namespace tthex {

namespace {

using namespace detail;

// One Jacobian term of sj_kernel: a, b, c are the three edge vectors.
template <int L, bool First>
[[gnu::always_inline]] inline void sj_term(const double* ax, const double* ay,
                                           const double* az, const double* bx,
                                           const double* by, const double* bz,
                                           const double* cx, const double* cy,
                                           const double* cz, double* s2,
                                           double* dg) {
  for (int l = 0; l < L; ++l) {
    const double la = (ax[l] * ax[l] + ay[l] * ay[l]) + az[l] * az[l];
    const double lb = (bx[l] * bx[l] + by[l] * by[l]) + bz[l] * bz[l];
    const double lc = (cx[l] * cx[l] + cy[l] * cy[l]) + cz[l] * cz[l];
    const double kx = by[l] * cz[l] - bz[l] * cy[l];
    const double ky = bz[l] * cx[l] - bx[l] * cz[l];
    const double kz = bx[l] * cy[l] - by[l] * cx[l];
    const double det = (ax[l] * kx + ay[l] * ky) + az[l] * kz;
    const double t = det * std::fabs(det) / ((la * lb) * lc);
    // branch-free, so that the lane loop vectorizes
    const double shrt = (la <= kVerdictMin ? 1.0 : 0.0) +
                        (lb <= kVerdictMin ? 1.0 : 0.0) +
                        (lc <= kVerdictMin ? 1.0 : 0.0);
    const double prev = First ? kVerdictMax * kVerdictMax : s2[l];
    s2[l] = t < prev ? t : prev;
    dg[l] = (First ? 0.0 : dg[l]) + shrt;
  }
}

// Verdict's hex scaled Jacobian for L hexes at once, structure of arrays
// x[corner][coord][lane], written lane-innermost so that it vectorizes; the
// same operations in the same order for any L, so results do not depend on
// the batch size (L = 1 is the scalar path).
template <int L>
[[gnu::always_inline]] inline void sj_kernel(const double (&x)[8][3][L],
                                             double (&out)[L]) {
  double sj2[L], deg[L];
  double e[3][3][L];  // principal axes e1..e3, per coordinate
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) {
      e[0][d][l] = (((x[1][d][l] + x[2][d][l]) + x[5][d][l]) + x[6][d][l]) -
                   (((x[0][d][l] + x[3][d][l]) + x[4][d][l]) + x[7][d][l]);
      e[1][d][l] = (((x[2][d][l] + x[3][d][l]) + x[6][d][l]) + x[7][d][l]) -
                   (((x[0][d][l] + x[1][d][l]) + x[4][d][l]) + x[5][d][l]);
      e[2][d][l] = (((x[4][d][l] + x[5][d][l]) + x[6][d][l]) + x[7][d][l]) -
                   (((x[0][d][l] + x[1][d][l]) + x[2][d][l]) + x[3][d][l]);
    }
  sj_term<L, true>(e[0][0], e[0][1], e[0][2], e[1][0], e[1][1], e[1][2],
                   e[2][0], e[2][1], e[2][2], sj2, deg);
  for (int i = 0; i < 8; ++i) {
    double v[3][3][L];
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        for (int l = 0; l < L; ++l)
          v[k][d][l] = x[kNbr[i][k]][d][l] - x[i][d][l];
    sj_term<L, false>(v[0][0], v[0][1], v[0][2], v[1][0], v[1][1], v[1][2],
                      v[2][0], v[2][1], v[2][2], sj2, deg);
  }
  for (int l = 0; l < L; ++l)
    out[l] = deg[l] > 0 ? kVerdictMax : fix_nan(clamp_v(unsquare(sj2[l])));
}

inline double sj_one(const HexPoints& p) {
  double x[8][3][1], out[1];
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d) x[a][d][0] = p[a][d];
  sj_kernel<1>(x, out);
  return out[0];
}

// min_detj_centroid_gauss() (core/hex_geometry.h) for L hexes at once, in
// the same structure of arrays: the same operations in the same order as
// HexJacobian::det() (Eigen evaluates the columns coefficient-wise, the cross
// product as (y z' - z y', ...) and the dot product as (a0 b0 + a1 b1) +
// a2 b2), so each lane's value is bit-identical to the scalar one.
template <int L>
[[gnu::always_inline]] inline void detj_kernel(const double (&x)[8][3][L],
                                               double (&out)[L]) {
  // er, es, et, ers, ert, est, erst, per coordinate
  double e[7][3][L];
  for (int d = 0; d < 3; ++d)
    for (int l = 0; l < L; ++l) {
      const double x0 = x[0][d][l], x1 = x[1][d][l], x2 = x[2][d][l],
                   x3 = x[3][d][l], x4 = x[4][d][l], x5 = x[5][d][l],
                   x6 = x[6][d][l], x7 = x[7][d][l];
      e[0][d][l] = (((x1 - x0) + (x2 - x3)) + (x5 - x4)) + (x6 - x7);
      e[1][d][l] = (((x3 - x0) + (x2 - x1)) + (x7 - x4)) + (x6 - x5);
      e[2][d][l] = (((x4 - x0) + (x5 - x1)) + (x6 - x2)) + (x7 - x3);
      e[3][d][l] = (((x0 - x1) + (x2 - x3)) + (x4 - x5)) + (x6 - x7);
      e[4][d][l] = (((x0 - x1) + (x3 - x2)) + (x5 - x4)) + (x6 - x7);
      e[5][d][l] = (((x0 - x3) + (x1 - x2)) + (x7 - x4)) + (x6 - x5);
      e[6][d][l] = (((x1 - x0) + (x3 - x2)) + (x4 - x5)) + (x6 - x7);
    }
  auto det = [&e](double r, double s, double t, double(&dt)[L]) {
    const double st = s * t, rt = r * t, rs = r * s;
    for (int l = 0; l < L; ++l) {
      double j[3][3];
      for (int d = 0; d < 3; ++d) {
        j[0][d] = 0.125 * (((e[0][d][l] + s * e[3][d][l]) + t * e[4][d][l]) +
                           st * e[6][d][l]);
        j[1][d] = 0.125 * (((e[1][d][l] + r * e[3][d][l]) + t * e[5][d][l]) +
                           rt * e[6][d][l]);
        j[2][d] = 0.125 * (((e[2][d][l] + r * e[4][d][l]) + s * e[5][d][l]) +
                           rs * e[6][d][l]);
      }
      const double cx = j[1][1] * j[2][2] - j[1][2] * j[2][1];
      const double cy = j[1][2] * j[2][0] - j[1][0] * j[2][2];
      const double cz = j[1][0] * j[2][1] - j[1][1] * j[2][0];
      dt[l] = (j[0][0] * cx + j[0][1] * cy) + j[0][2] * cz;
    }
  };
  det(0, 0, 0, out);
  const double g = 0.57735026918962576451;  // as min_detj_centroid_gauss()
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    double d[L];
    det(g * c[0], g * c[1], g * c[2], d);
    for (int l = 0; l < L; ++l)
      if (!(d[l] >= out[l])) out[l] = d[l];  // also propagates NaN
  }
}

[[gnu::target_clones("avx2", "default")]] void detj_batch(
    const double (&x)[8][3][kSjLanes], double (&out)[kSjLanes]) {
  detj_kernel<kSjLanes>(x, out);
}

// Runs kernel over n hexes in batches of kSjLanes; the last batch is padded
// with copies of the last hex (lanes are independent).
template <class Kernel>
void for_batches(const HexPoints* x, std::size_t n, double* out, Kernel k) {
  double b[8][3][kSjLanes], r[kSjLanes];
  for (std::size_t i = 0; i < n; i += kSjLanes) {
    const std::size_t m = std::min<std::size_t>(kSjLanes, n - i);
    for (int l = 0; l < kSjLanes; ++l) {
      const HexPoints& h =
          x[i + std::min<std::size_t>(static_cast<std::size_t>(l), m - 1)];
      for (int a = 0; a < 8; ++a)
        for (int d = 0; d < 3; ++d) b[a][d][l] = h[a][d];
    }
    k(b, r);
    for (std::size_t l = 0; l < m; ++l) out[i + l] = r[l];
  }
}

}  // namespace

namespace detail {
// A batch of hexes for the vectorized scaled Jacobian; built for AVX2 too
// (selected at run time), with identical results (no FMA contraction).
[[gnu::target_clones("avx2", "default")]] void sj_batch(
    const double (&x)[8][3][kSjLanes], double (&out)[kSjLanes]) {
  sj_kernel<kSjLanes>(x, out);
}
}  // namespace detail

double hex_scaled_jacobian(const HexPoints& x) { return sj_one(x); }

double hex_min_detj_reported(const HexPoints& x) {
  const Efg e = principal_axes(x);
  return min_detj_reported(x, det3(e.e1, e.e2, e.e3) * (1.0 / 512.0));
}

void hex_scaled_jacobians(std::span<const HexPoints> x, std::span<double> out) {
  assert(out.size() >= x.size());
  for_batches(x.data(), x.size(), out.data(),
              [](const double(&b)[8][3][kSjLanes], double(&r)[kSjLanes]) {
                sj_batch(b, r);
              });
}

void hex_min_detj_centroid_gauss(std::span<const HexPoints> x,
                                 std::span<double> out) {
  assert(out.size() >= x.size());
  for_batches(x.data(), x.size(), out.data(),
              [](const double(&b)[8][3][kSjLanes], double(&r)[kSjLanes]) {
                detj_batch(b, r);
              });
}

}  // namespace tthex
