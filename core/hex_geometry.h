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
inline Point trilinear_point(const HexPoints& x, Scalar r, Scalar s,
                             Scalar t) {
  Point p = Point::Zero();
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    p += 0.125 * (1 + c[0] * r) * (1 + c[1] * s) * (1 + c[2] * t) * x[a];
  }
  return p;
}

//! det J at the centroid and at the 8 Gauss points (+-1/sqrt3): the thesis's
//! element verification (3.1.2). Returns the minimum of the 9 values.
inline Scalar min_detj_centroid_gauss(const HexPoints& x) {
  Scalar m = trilinear_jacobian(x, 0, 0, 0).determinant();
  const Scalar g = 1.0 / std::sqrt(3.0);
  for (int a = 0; a < 8; ++a) {
    const auto& c = ref::kCornerRst[a];
    const Scalar d =
        trilinear_jacobian(x, g * c[0], g * c[1], g * c[2]).determinant();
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
