// tthex -- the hex Jacobian kernels that the element, dicing, smoothing,
// coarsening and the quality metrics share: Verdict's hex scaled Jacobian and
// the thesis's smallest det J at the centroid and the 8 Gauss points, for one
// hex or vectorized over many (each lane bit-identical to the single call).
// Degenerate input never yields NaN from the scaled Jacobian: values are
// clamped to +-kVerdictMax as Verdict does.
#pragma once

#include "core/hex_geometry.h"

#include <span>

namespace tthex {

//! Verdict's VERDICT_DBL_MAX / VERDICT_DBL_MIN (verdict.h).
inline constexpr double kVerdictMax = 1.0e30;
inline constexpr double kVerdictMin = 1.0e-30;

//! Verdict's hex scaled Jacobian alone (cheaper than hexmesh/quality's
//! hex_quality()).
double hex_scaled_jacobian(const HexPoints& x);
//! hex_scaled_jacobian() of each of many hexes (vectorized; each result
//! bit-identical to the single-hex call). \pre out.size() >= x.size()
void hex_scaled_jacobians(std::span<const HexPoints> x, std::span<double> out);
//! min_detj_centroid_gauss() (core/hex_geometry.h) of each of many hexes
//! (vectorized; each result bit-identical). \pre out.size() >= x.size()
void hex_min_detj_centroid_gauss(std::span<const HexPoints> x,
                                 std::span<double> out);
//! The smallest det J at the centroid and the 8 Gauss points exactly as
//! hexmesh/quality's hex_quality() computes detj_centroid and detj_gauss_min (a
//! different summation from min_detj_centroid_gauss(), so near 0 the two can
//! differ in sign); is_inverted(hex_quality(x)) == !(hex_min_detj_reported(x) >
//! 0).
double hex_min_detj_reported(const HexPoints& x);
}  // namespace tthex
