// tthex -- trilinear geometry of a hex from its 8 corners.
#pragma once

#include "core/reference_hex.h"
#include "core/types.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace tthex {

using HexPoints = std::array<Point, 8>;
using Mat3 = Eigen::Matrix<Scalar, 3, 3>;

//! Jacobian dx/d(r,s,t) of the trilinear map at (r,s,t) in [-1,1]^3.
//! Columns are dx/dr, dx/ds, dx/dt.
inline Mat3 trilinear_jacobian(const HexPoints& x, Scalar r, Scalar s,
                               Scalar t) {
  Mat3 j = Mat3::Zero();
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    const Scalar dr = 0.125 * c[0] * (1 + c[1] * s) * (1 + c[2] * t);
    const Scalar ds = 0.125 * c[1] * (1 + c[0] * r) * (1 + c[2] * t);
    const Scalar dt = 0.125 * c[2] * (1 + c[0] * r) * (1 + c[1] * s);
    j.col(0) += dr * x[a];
    j.col(1) += ds * x[a];
    j.col(2) += dt * x[a];
  }
  return j;
}

//! Position of the trilinear map at (r,s,t).
inline Point trilinear_point(const HexPoints& x, Scalar r, Scalar s, Scalar t) {
  Point p = Point::Zero();
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    p += 0.125 * (1 + c[0] * r) * (1 + c[1] * s) * (1 + c[2] * t) * x[a];
  }
  return p;
}

//! The trilinear map's Jacobian as a polynomial: with the 7 sums
//! e_K = sum_a (prod_{k in K} c_a[k]) x_a over the corners' reference signs,
//! dx/dr = (e_r + s e_rs + t e_rt + s t e_rst) / 8, and cyclically. Cheaper
//! than trilinear_jacobian() when J is wanted at several points.
struct HexJacobian {
  Point er, es, et, ers, ert, est, erst;
  explicit HexJacobian(const HexPoints& x) {
    // corners: r sign = - + + - - + + -, s sign = - - + + - - + +,
    // t sign = - - - - + + + +
    er = (x[1] - x[0]) + (x[2] - x[3]) + (x[5] - x[4]) + (x[6] - x[7]);
    es = (x[3] - x[0]) + (x[2] - x[1]) + (x[7] - x[4]) + (x[6] - x[5]);
    et = (x[4] - x[0]) + (x[5] - x[1]) + (x[6] - x[2]) + (x[7] - x[3]);
    ers = (x[0] - x[1]) + (x[2] - x[3]) + (x[4] - x[5]) + (x[6] - x[7]);
    ert = (x[0] - x[1]) + (x[3] - x[2]) + (x[5] - x[4]) + (x[6] - x[7]);
    est = (x[0] - x[3]) + (x[1] - x[2]) + (x[7] - x[4]) + (x[6] - x[5]);
    erst = (x[1] - x[0]) + (x[3] - x[2]) + (x[4] - x[5]) + (x[6] - x[7]);
  }
  [[nodiscard]] Mat3 at(Scalar r, Scalar s, Scalar t) const {
    Mat3 j;
    j.col(0) = 0.125 * (er + s * ers + t * ert + (s * t) * erst);
    j.col(1) = 0.125 * (es + r * ers + t * est + (r * t) * erst);
    j.col(2) = 0.125 * (et + r * ert + s * est + (r * s) * erst);
    return j;
  }
  [[nodiscard]] Scalar det(Scalar r, Scalar s, Scalar t) const {
    const Mat3 j = at(r, s, t);
    return j.col(0).dot(j.col(1).cross(j.col(2)));
  }
};

//! det J at the centroid and at the 8 Gauss points (+-1/sqrt3): the thesis's
//! element verification (3.1.2). Returns the minimum of the 9 values.
inline Scalar min_detj_centroid_gauss(const HexPoints& x) {
  const HexJacobian jac(x);
  Scalar m = jac.det(0, 0, 0);
  const Scalar g = 0.57735026918962576451;  // 1/sqrt(3)
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    const Scalar d = jac.det(g * c[0], g * c[1], g * c[2]);
    if (!(d >= m)) m = d;  // also propagates NaN
  }
  return m;
}

//! Exact volume of the trilinear map (integral of det J; a 2x2x2 Gauss rule
//! is exact since det J is a polynomial of degree <= 2 in each variable).
inline Scalar trilinear_volume(const HexPoints& x) {
  const Scalar g = 1.0 / std::sqrt(3.0);
  Scalar v = 0;
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    v += trilinear_jacobian(x, g * c[0], g * c[1], g * c[2]).determinant();
  }
  return v;
}

}  // namespace tthex
