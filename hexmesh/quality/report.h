// tthex -- the quality report: acceptable ranges (the thesis's TTH tolerances
// and Verdict's), per-metric statistics, histograms, the worst elements, and
// their text, SVG and CSV forms. Built on the metrics of metrics.h.
#pragma once

#include "hexmesh/quality/metrics.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tthex {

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
  std::size_t aspect_out = 0;    //!< outside_thesis_aspect()
  std::size_t skew_out = 0;      //!< outside_thesis_skew()
  std::vector<WorstCell> worst;  //!< up to 10, ascending scaled Jacobian
  std::vector<Histogram> histograms;
};

//! Acceptable range of a hex metric, or nullptr if none is defined: the
//! thesis's TTH tolerances for the KK/DP/det J metrics, Verdict's manual
//! (via vtkMeshQuality / ParaView docs) for the Verdict set.
const AcceptableRange* hex_acceptable_range(std::string_view metric);
const AcceptableRange* tet_acceptable_range(std::string_view metric);

//! The thesis's TTH tolerances, with the bounds of hex_acceptable_range()
//! (the only place they are written): the KK aspect ratio is not below the
//! upper end of "kk_aspect_ratio_max"'s range (or is NaN) ...
bool outside_thesis_aspect(const HexQuality& q);
//! ... a KK skew angle is outside [lo of "kk_skew_min_deg", hi of
//! "kk_skew_max_deg"] deg (or is NaN).
bool outside_thesis_skew(const HexQuality& q);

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
void write_quality_csv(const std::string& path,
                       const std::vector<HexQuality>& q,
                       const std::vector<std::int64_t>* ids = nullptr);
void write_quality_csv(const std::string& path,
                       const std::vector<TetQuality>& q,
                       const std::vector<std::int64_t>* ids = nullptr);

}  // namespace tthex
