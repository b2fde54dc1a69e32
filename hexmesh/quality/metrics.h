// tthex -- element quality: the thesis's hex metrics (det J at centroid,
// Gauss points and corners; Kerlick-Klopfer aspect ratios and skew angles;
// distortion parameter DP) and the Verdict hex/tet set that VTK's
// vtkMeshQuality, ParaView and Cubit report, numerically equal to Verdict's
// definitions (V_HexMetric.cpp / V_TetMetric.cpp).
//
// Geometry: every hex metric uses the trilinear map of the 8 corners (slots
// 0-7, VTK_HEXAHEDRON order). For 8- to 26-node transition elements the
// optional midedge/midface nodes are ignored: they lie on the corners'
// trilinear geometry by construction (a finer neighbour's corner on a coarse
// face), so the element's shape is its corners' shape.
//
// Parametric convention for the thesis metrics: (r,s,t) in [-1,1]^3 as in
// core/hex_geometry.h, so the unit cube has det J = 1/8 everywhere. Verdict's
// `jacobian` uses edge vectors instead (unit cube: 1).
//
// Degenerate input (coincident corners, zero volume, NaN coordinates) never
// crashes and never yields NaN: values follow Verdict (clamped to
// +-kVerdictMax = 1e30, Verdict's VERDICT_DBL_MAX); where Verdict itself
// would return NaN, the value is kVerdictMax.
#pragma once

#include "core/cell_field.h"
#include "core/hex_geometry.h"
#include "core/hex_jacobian.h"
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace tthex {

//! All metrics of one hex. Field names are the --cells CSV columns and the
//! .vtu cell-data names.
struct HexQuality {
  // Verdict (same names and values as vtkMeshQuality's hex measures)
  double volume = 0;           //!< exact volume of the trilinear map
  double jacobian = 0;         //!< min det of corner edge vectors / centre
  double scaled_jacobian = 0;  //!< min normalized det, 8 corners + centre
  double skew = 0;
  double taper = 0;
  double oddy = 0;
  double condition = 0;  //!< = max_aspect_frobenius (Verdict's alias)
  double max_aspect_frobenius = 0;
  double shear = 0;
  double shape = 0;
  double distortion = 0;  //!< 8 * min det J (Gauss pts, nodes) / volume
  double edge_ratio = 0;  //!< Verdict's formula, see metrics.cpp
  double stretch = 0;
  double diagonal = 0;
  // thesis (det J in [-1,1]^3 parameters)
  double detj_centroid = 0;
  double detj_gauss_min = 0;       //!< min over the 8 Gauss points +-1/sqrt3
  double detj_corner_min = 0;      //!< min over the 8 corners
  double kk_aspect_ratio_max = 0;  //!< max sqrt(g_ii/g_jj), g=J^T J at centroid
  double kk_skew_min_deg = 0;      //!< min acos(g_ij/sqrt(g_ii g_jj))
  double kk_skew_max_deg = 0;      //!< max of the 3 skew angles
  double dp = 0;  //!< detj_corner_min / detj_centroid; -1e30 if centroid <= 0
};

inline constexpr std::size_t kHexMetricCount = 21;
//! Metric names in CSV column order (HexQuality field order).
inline constexpr std::array<std::string_view, kHexMetricCount> kHexMetricNames =
    {"volume",
     "jacobian",
     "scaled_jacobian",
     "skew",
     "taper",
     "oddy",
     "condition",
     "max_aspect_frobenius",
     "shear",
     "shape",
     "distortion",
     "edge_ratio",
     "stretch",
     "diagonal",
     "detj_centroid",
     "detj_gauss_min",
     "detj_corner_min",
     "kk_aspect_ratio_max",
     "kk_skew_min_deg",
     "kk_skew_max_deg",
     "dp"};
//! Member pointers in the same order: q.*kHexMetricFields[i].
inline constexpr std::array<double HexQuality::*, kHexMetricCount>
    kHexMetricFields = {&HexQuality::volume,
                        &HexQuality::jacobian,
                        &HexQuality::scaled_jacobian,
                        &HexQuality::skew,
                        &HexQuality::taper,
                        &HexQuality::oddy,
                        &HexQuality::condition,
                        &HexQuality::max_aspect_frobenius,
                        &HexQuality::shear,
                        &HexQuality::shape,
                        &HexQuality::distortion,
                        &HexQuality::edge_ratio,
                        &HexQuality::stretch,
                        &HexQuality::diagonal,
                        &HexQuality::detj_centroid,
                        &HexQuality::detj_gauss_min,
                        &HexQuality::detj_corner_min,
                        &HexQuality::kk_aspect_ratio_max,
                        &HexQuality::kk_skew_min_deg,
                        &HexQuality::kk_skew_max_deg,
                        &HexQuality::dp};

//! Every metric of one hex (corners in reference_hex order).
HexQuality hex_quality(const HexPoints& x);
//! Thesis 3.1.2: inverted when det J <= 0 at the centroid or a Gauss point
//! (NaN counts as inverted).
inline bool is_inverted(const HexQuality& q) {
  return !(q.detj_centroid > 0 && q.detj_gauss_min > 0);
}
//! Thesis Table 2.1: severely distorted when DP <= 0 (a corner's det J <= 0,
//! or the centroid's; NaN counts).
inline bool is_dp_nonpositive(const HexQuality& q) { return !(q.dp > 0); }
//! The report's verdict on a hex without the other metrics: equals
//! !is_inverted(q) && !is_dp_nonpositive(q) for q = hex_quality(x), to the
//! bit (the same expressions). A hex that passes has det J > 0 at its
//! centroid, its 8 Gauss points and its 8 corners. min_detj, when given,
//! gets hex_min_detj_reported(x) (computed on the way).
bool hex_valid_reported(const HexPoints& x, double* min_detj = nullptr);

//! Metrics of one tet (a,b,c,d), Verdict's definitions.
struct TetQuality {
  double volume = 0;            //!< signed, positive for VTK orientation
  double aspect_ratio = 0;      //!< Verdict tet_aspect_ratio
  double radius_ratio = 0;      //!< Verdict tet_radius_ratio
  double min_dihedral_deg = 0;  //!< Verdict tet_minimum_angle
  double scaled_jacobian = 0;   //!< Verdict tet_scaled_jacobian
};
inline constexpr std::size_t kTetMetricCount = 5;
inline constexpr std::array<std::string_view, kTetMetricCount> kTetMetricNames =
    {"volume", "aspect_ratio", "radius_ratio", "min_dihedral_deg",
     "scaled_jacobian"};
inline constexpr std::array<double TetQuality::*, kTetMetricCount>
    kTetMetricFields = {&TetQuality::volume, &TetQuality::aspect_ratio,
                        &TetQuality::radius_ratio,
                        &TetQuality::min_dihedral_deg,
                        &TetQuality::scaled_jacobian};
TetQuality tet_quality(const Point& a, const Point& b, const Point& c,
                       const Point& d);

// ---- whole meshes -----------------------------------------------------------

//! Options of the mesh-level functions.
struct QualityOptions {
  //! Worker threads; 0 = all hardware threads. Blocks of cells are
  //! contiguous, so results are identical for any thread count.
  unsigned threads = 1;
};

//! Metrics of every live cell in cell-id order (row i = i-th live cell).
std::vector<HexQuality> compute_quality(const HexMesh& m,
                                        const QualityOptions& opt = {});
//! Calls f(row, metrics) for every live cell (row i = i-th live cell),
//! from `opt.threads` threads at once (each row once; f must be safe to call
//! concurrently for different rows): the metrics without the 168 bytes per
//! cell that compute_quality() keeps, for callers that reduce them.
void for_each_hex_quality(
    const HexMesh& m, const QualityOptions& opt,
    const std::function<void(std::size_t, const HexQuality&)>& f);
//! Scaled Jacobian of every live cell in cell-id order.
std::vector<double> compute_scaled_jacobian(const HexMesh& m,
                                            const QualityOptions& opt = {});
//! Metrics of every tet in order.
std::vector<TetQuality> compute_quality(const TetMesh& m,
                                        const QualityOptions& opt = {});

//! Every metric as cell data named as in kHexMetricNames (for .vtu output).
std::vector<CellField> quality_cell_fields(const std::vector<HexQuality>& q);
std::vector<CellField> quality_cell_fields(const HexMesh& m,
                                           const QualityOptions& opt = {});
std::vector<CellField> quality_cell_fields(const std::vector<TetQuality>& q);

}  // namespace tthex
