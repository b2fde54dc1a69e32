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

#include "core/hex_geometry.h"
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "hexmesh/mesh_io.h"

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tthex {

//! Verdict's VERDICT_DBL_MAX / VERDICT_DBL_MIN (verdict.h).
inline constexpr double kVerdictMax = 1.0e30;
inline constexpr double kVerdictMin = 1.0e-30;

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
  double edge_ratio = 0;  //!< Verdict's formula, see quality.cpp
  double stretch = 0;
  double diagonal = 0;
  // thesis (det J in [-1,1]^3 parameters)
  double detj_centroid = 0;
  double detj_gauss_min = 0;   //!< min over the 8 Gauss points +-1/sqrt3
  double detj_corner_min = 0;  //!< min over the 8 corners
  double kk_aspect_ratio_max = 0;  //!< max sqrt(g_ii/g_jj), g=J^T J at centroid
  double kk_skew_min_deg = 0;      //!< min acos(g_ij/sqrt(g_ii g_jj))
  double kk_skew_max_deg = 0;      //!< max of the 3 skew angles
  double dp = 0;  //!< detj_corner_min / detj_centroid; -1e30 if centroid <= 0
};

inline constexpr std::size_t kHexMetricCount = 21;
//! Metric names in CSV column order (HexQuality field order).
inline constexpr std::array<std::string_view, kHexMetricCount> kHexMetricNames =
    {"volume",          "jacobian",        "scaled_jacobian",
     "skew",            "taper",           "oddy",
     "condition",       "max_aspect_frobenius", "shear",
     "shape",           "distortion",      "edge_ratio",
     "stretch",         "diagonal",        "detj_centroid",
     "detj_gauss_min",  "detj_corner_min", "kk_aspect_ratio_max",
     "kk_skew_min_deg", "kk_skew_max_deg", "dp"};
//! Member pointers in the same order: q.*kHexMetricFields[i].
inline constexpr std::array<double HexQuality::*, kHexMetricCount>
    kHexMetricFields = {
        &HexQuality::volume,          &HexQuality::jacobian,
        &HexQuality::scaled_jacobian, &HexQuality::skew,
        &HexQuality::taper,           &HexQuality::oddy,
        &HexQuality::condition,       &HexQuality::max_aspect_frobenius,
        &HexQuality::shear,           &HexQuality::shape,
        &HexQuality::distortion,      &HexQuality::edge_ratio,
        &HexQuality::stretch,         &HexQuality::diagonal,
        &HexQuality::detj_centroid,   &HexQuality::detj_gauss_min,
        &HexQuality::detj_corner_min, &HexQuality::kk_aspect_ratio_max,
        &HexQuality::kk_skew_min_deg, &HexQuality::kk_skew_max_deg,
        &HexQuality::dp};

//! Every metric of one hex (corners in reference_hex order).
HexQuality hex_quality(const HexPoints& x);
//! Verdict's hex scaled Jacobian alone (cheaper than hex_quality()).
double hex_scaled_jacobian(const HexPoints& x);
//! hex_scaled_jacobian() of each of many hexes (vectorized; each result
//! bit-identical to the single-hex call). \pre out.size() >= x.size()
void hex_scaled_jacobians(std::span<const HexPoints> x, std::span<double> out);
//! min_detj_centroid_gauss() (core/hex_geometry.h) of each of many hexes
//! (vectorized; each result bit-identical). \pre out.size() >= x.size()
void hex_min_detj_centroid_gauss(std::span<const HexPoints> x,
                                 std::span<double> out);
//! The smallest det J at the centroid and the 8 Gauss points exactly as
//! hex_quality() computes detj_centroid and detj_gauss_min (a different
//! summation from min_detj_centroid_gauss(), so near 0 the two can differ in
//! sign); is_inverted(hex_quality(x)) == !(hex_min_detj_reported(x) > 0).
double hex_min_detj_reported(const HexPoints& x);
//! Thesis 3.1.2: inverted when det J <= 0 at the centroid or a Gauss point
//! (NaN counts as inverted).
inline bool is_inverted(const HexQuality& q) {
  return !(q.detj_centroid > 0 && q.detj_gauss_min > 0);
}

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
                        &TetQuality::radius_ratio, &TetQuality::min_dihedral_deg,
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

// ---- report -----------------------------------------------------------------

//! An acceptable range [lo, hi] of a metric and where it comes from.
struct AcceptableRange {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;  //!< (lo, ...) / (..., hi)
  const char* source = "";
  [[nodiscard]] bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

//! Statistics of one metric over a mesh.
struct MetricStats {
  std::string name;
  double min = 0, mean = 0, max = 0;  //!< over all elements
  std::size_t count = 0;
  bool has_range = false;
  AcceptableRange range;
  std::size_t outside = 0;  //!< elements outside range
  double outside_pct = 0;
};

//! A histogram of one metric; values with |v| >= kVerdictMax (degenerate)
//! are counted apart and left out of the bins.
struct Histogram {
  std::string name;
  double lo = 0, hi = 0;
  std::vector<std::size_t> bins;
  std::size_t degenerate = 0;
  bool has_range = false;
  AcceptableRange range;
};

//! One of the worst elements by scaled Jacobian.
struct WorstCell {
  std::size_t row = 0;  //!< position in compute_quality()'s output
  //! The element's id as files and messages give it: hex: cell id + 1 (the
  //! file's element id for a mesh read from a file); tet: position + 1, or
  //! the file's id where the caller maps it (tthex quality does).
  std::int64_t id = 0;
  double scaled_jacobian = 0;
  Point centroid = Point::Zero();
};

//! A mesh's quality summary.
struct QualitySummary {
  bool tets = false;  //!< tet metrics (kTetMetricNames) instead of hex
  std::size_t elements = 0;
  std::vector<MetricStats> metrics;  //!< in column order
  // thesis (hex meshes): TTH tolerances, section 3.1 and Table 2.1
  std::size_t inverted = 0;  //!< det J <= 0 at centroid or a Gauss point
  double inverted_pct = 0;
  std::size_t dp_nonpositive = 0;  //!< severely distorted, DP <= 0
  double dp_nonpositive_pct = 0;
  std::size_t aspect_out = 0;  //!< kk_aspect_ratio_max >= 2.5
  std::size_t skew_out = 0;    //!< a KK skew angle outside [45, 135] deg
  std::vector<WorstCell> worst;  //!< up to 10, ascending scaled Jacobian
  std::vector<Histogram> histograms;
};

//! Acceptable range of a hex metric, or nullptr if none is defined: the
//! thesis's TTH tolerances for the KK/DP/det J metrics, Verdict's manual
//! (via vtkMeshQuality / ParaView docs) for the Verdict set.
const AcceptableRange* hex_acceptable_range(std::string_view metric);
const AcceptableRange* tet_acceptable_range(std::string_view metric);

//! Summary of a hex mesh's metrics; `q` is compute_quality(m).
QualitySummary summarize(const HexMesh& m, const std::vector<HexQuality>& q,
                         int histogram_bins = 20);
QualitySummary summarize(const TetMesh& m, const std::vector<TetQuality>& q,
                         int histogram_bins = 20);

//! Multi-line table for a terminal: per-metric min/mean/max/outside, the
//! thesis's counts and the worst elements.
std::string format_summary(const QualitySummary& s);
//! A few lines for the end of `tthex mesh`.
std::string format_summary_short(const QualitySummary& s);
//! Text histograms (one block per histogram, bars of '#').
std::string format_histograms(const QualitySummary& s, int width = 50);
//! An SVG page of the summary's histograms, acceptable ranges shaded.
std::string histogram_svg(const QualitySummary& s, const std::string& title);

//! Writes --cells CSV: header "id," + metric names, one row per element;
//! id is ids[i] when given (the file's element ids), else i + 1 (position in
//! file order, counted from 1). \throw IoError
void write_quality_csv(const std::string& path, const std::vector<HexQuality>& q,
                       const std::vector<std::int64_t>* ids = nullptr);
void write_quality_csv(const std::string& path, const std::vector<TetQuality>& q,
                       const std::vector<std::int64_t>* ids = nullptr);

}  // namespace tthex
