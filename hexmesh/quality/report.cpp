// tthex -- quality report: acceptable ranges, summary statistics, worst
// elements, text and SVG histograms, per-cell CSV.
#include "hexmesh/quality/report.h"
#include "core/error.h"
#include "core/file_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace tthex {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kVerdict =
    "Verdict Library Reference Manual (Stimpson et al., Sandia 2007)";
constexpr const char* kThesis = "thesis 3.1 / Table 2.1 (TTH tolerances)";

struct NamedRange {
  std::string_view name;
  AcceptableRange r;
};

// Hex: Verdict manual's acceptable ranges (as also tabulated by the VTK /
// ParaView / PyVista documentation of vtkMeshQuality); the manual gives none
// for edge_ratio. Thesis: aspect ratio < 2.5, skew 45-135 deg, det J > 0,
// DP > 0.
const NamedRange kHexRanges[] = {
    {"volume", {0, kInf, false, false, kVerdict}},
    {"jacobian", {0, kInf, false, false, kVerdict}},
    {"scaled_jacobian", {0.5, 1, false, false, kVerdict}},
    {"skew", {0, 0.5, false, false, kVerdict}},
    {"taper", {0, 0.5, false, false, kVerdict}},
    {"oddy", {0, 0.5, false, false, kVerdict}},
    {"condition", {1, 8, false, false, kVerdict}},
    {"max_aspect_frobenius", {1, 3, false, false, kVerdict}},
    {"shear", {0.3, 1, false, false, kVerdict}},
    {"shape", {0.3, 1, false, false, kVerdict}},
    {"distortion", {0.5, 1, false, false, kVerdict}},
    {"stretch", {0.25, 1, false, false, kVerdict}},
    {"diagonal", {0.65, 1, false, false, kVerdict}},
    {"detj_centroid", {0, kInf, true, false, kThesis}},
    {"detj_gauss_min", {0, kInf, true, false, kThesis}},
    {"detj_corner_min", {0, kInf, true, false, kThesis}},
    {"kk_aspect_ratio_max", {1, 2.5, false, true, kThesis}},
    {"kk_skew_min_deg", {45, 135, false, false, kThesis}},
    {"kk_skew_max_deg", {45, 135, false, false, kThesis}},
    {"dp", {0, kInf, true, false, kThesis}},
};

// Tet: Verdict manual; the minimum dihedral angle's upper end is the regular
// tet's acos(1/3) = 70.53 deg.
const NamedRange kTetRanges[] = {
    {"volume", {0, kInf, false, false, kVerdict}},
    {"aspect_ratio", {1, 3, false, false, kVerdict}},
    {"radius_ratio", {1, 3, false, false, kVerdict}},
    {"min_dihedral_deg", {40, 70.5288, false, false, kVerdict}},
    {"scaled_jacobian", {0.5, 1, false, false, kVerdict}},
};

template <std::size_t N>
const AcceptableRange* find_range(const NamedRange (&t)[N],
                                  std::string_view m) {
  for (const auto& r : t)
    if (r.name == m) return &r.r;
  return nullptr;
}

bool fixed_hist_range(std::string_view name, double& lo, double& hi) {
  if (name == "scaled_jacobian") {
    lo = -1;
    hi = 1;
    return true;
  }
  if (name.ends_with("_deg")) {
    lo = 0;
    hi = 180;
    return true;
  }
  return false;
}

Histogram make_histogram(std::string_view name, const std::vector<double>& v,
                         int bins, const AcceptableRange* range) {
  Histogram h;
  h.name = std::string(name);
  h.bins.assign(static_cast<std::size_t>(std::max(1, bins)), 0);
  if (range) {
    h.has_range = true;
    h.range = *range;
  }
  double lo = kInf, hi = -kInf;
  if (!fixed_hist_range(name, lo, hi)) {
    for (double x : v)
      if (std::fabs(x) < kVerdictMax) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    if (!(lo <= hi)) lo = hi = 0;
    if (hi - lo <= 1e-12 * std::max(1.0, std::fabs(lo))) {
      lo -= 0.5;
      hi += 0.5;
    }
  }
  h.lo = lo;
  h.hi = hi;
  const double w = (hi - lo) / static_cast<double>(h.bins.size());
  for (double x : v) {
    if (!(std::fabs(x) < kVerdictMax)) {
      ++h.degenerate;
      continue;
    }
    long b = static_cast<long>(std::floor((x - lo) / w));
    b = std::clamp(b, 0L, static_cast<long>(h.bins.size()) - 1);
    ++h.bins[static_cast<std::size_t>(b)];
  }
  return h;
}

// Statistics over columns of a metric struct T.
template <class T, std::size_t N>
void column_stats(QualitySummary& s, const std::vector<T>& q,
                  const std::array<std::string_view, N>& names,
                  const std::array<double T::*, N>& fields,
                  const AcceptableRange* (*range_of)(std::string_view)) {
  for (std::size_t k = 0; k < N; ++k) {
    MetricStats m;
    m.name = std::string(names[k]);
    m.count = q.size();
    const AcceptableRange* r = range_of(names[k]);
    if (r) {
      m.has_range = true;
      m.range = *r;
    }
    double mn = kInf, mx = -kInf, sum = 0;
    for (const T& e : q) {
      const double v = e.*fields[k];
      mn = std::min(mn, v);
      mx = std::max(mx, v);
      sum += v;
      if (r && !r->contains(v)) ++m.outside;
    }
    if (!q.empty()) {
      m.min = mn;
      m.max = mx;
      m.mean = sum / static_cast<double>(q.size());
      m.outside_pct = 100.0 * static_cast<double>(m.outside) /
                      static_cast<double>(q.size());
    }
    s.metrics.push_back(m);
  }
}

double pct(std::size_t a, std::size_t n) {
  return n ? 100.0 * static_cast<double>(a) / static_cast<double>(n) : 0.0;
}

template <class GetCentroid>
std::vector<WorstCell> worst_by_sj(const std::vector<double>& sj,
                                   GetCentroid&& centroid_of) {
  std::vector<std::size_t> idx(sj.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  const std::size_t k = std::min<std::size_t>(10, idx.size());
  std::partial_sort(idx.begin(), idx.begin() + static_cast<long>(k), idx.end(),
                    [&](std::size_t a, std::size_t b) {
                      // degenerate (+1e30) counts as worst
                      const double va = sj[a] >= kVerdictMax ? -kInf : sj[a];
                      const double vb = sj[b] >= kVerdictMax ? -kInf : sj[b];
                      return va < vb || (va == vb && a < b);
                    });
  std::vector<WorstCell> w;
  for (std::size_t i = 0; i < k; ++i) {
    WorstCell c;
    c.row = idx[i];
    c.scaled_jacobian = sj[idx[i]];
    centroid_of(idx[i], c);
    w.push_back(c);
  }
  return w;
}

const std::vector<std::string_view> kHexHistMetrics = {
    "scaled_jacobian", "shape",           "distortion", "kk_aspect_ratio_max",
    "kk_skew_min_deg", "kk_skew_max_deg", "dp"};

std::string fmt(double v) {
  char buf[32];
  if (v >= kVerdictMax) return "1e30";
  if (v <= -kVerdictMax) return "-1e30";
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string range_str(const MetricStats& m) {
  if (!m.has_range) return "-";
  std::string s = m.range.lo_open ? "(" : "[";
  s += fmt(m.range.lo) + ", ";
  s += std::isinf(m.range.hi) ? "inf" : fmt(m.range.hi);
  s += m.range.hi_open ? ")" : "]";
  return s;
}

}  // namespace

const AcceptableRange* hex_acceptable_range(std::string_view metric) {
  return find_range(kHexRanges, metric);
}
const AcceptableRange* tet_acceptable_range(std::string_view metric) {
  return find_range(kTetRanges, metric);
}

bool outside_thesis_aspect(const HexQuality& q) {
  static const double hi = hex_acceptable_range("kk_aspect_ratio_max")->hi;
  return !(q.kk_aspect_ratio_max < hi);
}

bool outside_thesis_skew(const HexQuality& q) {
  static const double lo = hex_acceptable_range("kk_skew_min_deg")->lo;
  static const double hi = hex_acceptable_range("kk_skew_max_deg")->hi;
  return !(q.kk_skew_min_deg >= lo && q.kk_skew_max_deg <= hi);
}

QualitySummary summarize(const HexMesh& m, const std::vector<HexQuality>& q,
                         int histogram_bins) {
  QualitySummary s;
  s.elements = q.size();
  column_stats(s, q, kHexMetricNames, kHexMetricFields, &hex_acceptable_range);
  for (const auto& e : q) {
    if (is_inverted(e)) ++s.inverted;
    if (is_dp_nonpositive(e)) ++s.dp_nonpositive;
    if (outside_thesis_aspect(e)) ++s.aspect_out;
    if (outside_thesis_skew(e)) ++s.skew_out;
  }
  s.inverted_pct = pct(s.inverted, s.elements);
  s.dp_nonpositive_pct = pct(s.dp_nonpositive, s.elements);

  std::vector<CellId> ids;
  ids.reserve(q.size());
  for (std::size_t c = 0; c < m.num_cell_slots() && ids.size() < q.size(); ++c)
    if (m.is_alive(CellId(c))) ids.push_back(CellId(c));
  std::vector<double> sj(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) sj[i] = q[i].scaled_jacobian;
  s.worst = worst_by_sj(sj, [&](std::size_t row, WorstCell& w) {
    if (row >= ids.size()) return;
    w.id = static_cast<std::int64_t>(ids[row].idx()) + 1;
    const HexPoints x = m.cell_points(ids[row]);
    Point c = Point::Zero();
    for (const auto& p : x) c += p;
    w.centroid = c / 8.0;
  });
  for (std::string_view name : kHexHistMetrics) {
    std::size_t k = 0;
    while (kHexMetricNames[k] != name) ++k;
    std::vector<double> v(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) v[i] = q[i].*kHexMetricFields[k];
    s.histograms.push_back(
        make_histogram(name, v, histogram_bins, hex_acceptable_range(name)));
  }
  return s;
}

QualitySummary summarize(const TetMesh& m, const std::vector<TetQuality>& q,
                         int histogram_bins) {
  QualitySummary s;
  s.tets = true;
  s.elements = q.size();
  column_stats(s, q, kTetMetricNames, kTetMetricFields, &tet_acceptable_range);
  for (const auto& e : q)
    if (!(e.volume > 0)) ++s.inverted;
  s.inverted_pct = pct(s.inverted, s.elements);
  std::vector<double> sj(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) sj[i] = q[i].scaled_jacobian;
  s.worst = worst_by_sj(sj, [&](std::size_t row, WorstCell& w) {
    w.id = static_cast<std::int64_t>(row) + 1;
    if (row >= m.num_tets()) return;
    const auto& t = m.tet(TetId(row));
    Point c = Point::Zero();
    for (NodeId v : t) c += m.point(v);
    w.centroid = c / 4.0;
  });
  for (std::size_t k = 1; k < kTetMetricCount; ++k) {
    std::vector<double> v(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) v[i] = q[i].*kTetMetricFields[k];
    s.histograms.push_back(
        make_histogram(kTetMetricNames[k], v, histogram_bins,
                       tet_acceptable_range(kTetMetricNames[k])));
  }
  return s;
}

std::string format_summary(const QualitySummary& s) {
  std::ostringstream os;
  char line[256];
  os << (s.tets ? "tets: " : "hexes: ") << s.elements << "\n";
  std::snprintf(line, sizeof line, "%-22s %13s %13s %13s  %-16s %10s %7s\n",
                "metric", "min", "mean", "max", "acceptable", "outside", "%");
  os << line;
  for (const auto& m : s.metrics) {
    std::snprintf(line, sizeof line, "%-22s %13s %13s %13s  %-16s %10s %7s\n",
                  m.name.c_str(), fmt(m.min).c_str(), fmt(m.mean).c_str(),
                  fmt(m.max).c_str(), range_str(m).c_str(),
                  m.has_range ? std::to_string(m.outside).c_str() : "-",
                  m.has_range ? fmt(m.outside_pct).c_str() : "-");
    os << line;
  }
  if (!s.tets) {
    const AcceptableRange& ar = *hex_acceptable_range("kk_aspect_ratio_max");
    const double skew_lo = hex_acceptable_range("kk_skew_min_deg")->lo;
    const double skew_hi = hex_acceptable_range("kk_skew_max_deg")->hi;
    os << "thesis (TTH tolerances): inverted (det J <= 0 at centroid or a "
          "Gauss point) "
       << s.inverted << " (" << fmt(s.inverted_pct) << " %), DP <= 0 "
       << s.dp_nonpositive << " (" << fmt(s.dp_nonpositive_pct)
       << " %), aspect ratio >= " << ar.hi << " " << s.aspect_out
       << ", skew outside " << skew_lo << "-" << skew_hi << " deg "
       << s.skew_out << "\n";
  } else {
    os << "inverted (volume <= 0): " << s.inverted << " ("
       << fmt(s.inverted_pct) << " %)\n";
  }
  if (!s.worst.empty()) {
    os << "worst " << s.worst.size()
       << " by scaled Jacobian (id: value at "
          "centroid):\n";
    for (const auto& w : s.worst) {
      std::snprintf(
          line, sizeof line, "  %10lld: %-12s at (%.6g, %.6g, %.6g)\n",
          static_cast<long long>(w.id), fmt(w.scaled_jacobian).c_str(),
          w.centroid.x(), w.centroid.y(), w.centroid.z());
      os << line;
    }
  }
  return os.str();
}

std::string format_summary_short(const QualitySummary& s) {
  std::ostringstream os;
  auto find = [&](std::string_view n) -> const MetricStats* {
    for (const auto& m : s.metrics)
      if (m.name == n) return &m;
    return nullptr;
  };
  const MetricStats* sj = find("scaled_jacobian");
  os << "quality: " << s.elements << (s.tets ? " tets" : " hexes");
  if (sj)
    os << ", scaled Jacobian min " << fmt(sj->min) << " mean " << fmt(sj->mean)
       << ", " << sj->outside << " (" << fmt(sj->outside_pct) << " %) < 0.5";
  os << ", inverted " << s.inverted;
  if (!s.tets) {
    os << ", DP <= 0 " << s.dp_nonpositive << " (" << fmt(s.dp_nonpositive_pct)
       << " %)";
    if (const MetricStats* ar = find("kk_aspect_ratio_max"))
      os << ", aspect ratio max " << fmt(ar->max);
  }
  os << "\n";
  return os.str();
}

std::string format_histograms(const QualitySummary& s, int width) {
  std::ostringstream os;
  char line[256];
  for (const auto& h : s.histograms) {
    std::size_t peak = 1;
    for (auto c : h.bins) peak = std::max(peak, c);
    os << h.name;
    if (h.has_range) {
      os << "  (acceptable " << (h.range.lo_open ? "(" : "[") << fmt(h.range.lo)
         << ", " << (std::isinf(h.range.hi) ? "inf" : fmt(h.range.hi))
         << (h.range.hi_open ? ")" : "]") << ")";
    }
    if (h.degenerate) os << "  degenerate: " << h.degenerate;
    os << "\n";
    for (std::size_t b = 0; b < h.bins.size(); ++b) {
      const double a = h.lo + (h.hi - h.lo) * static_cast<double>(b) /
                                  static_cast<double>(h.bins.size());
      const double a1 = h.lo + (h.hi - h.lo) * static_cast<double>(b + 1) /
                                   static_cast<double>(h.bins.size());
      const int n = static_cast<int>(std::lround(
          static_cast<double>(width) * static_cast<double>(h.bins[b]) /
          static_cast<double>(peak)));
      std::snprintf(line, sizeof line, "  %11.4g .. %-11.4g %10zu |%s\n", a, a1,
                    h.bins[b],
                    std::string(static_cast<std::size_t>(n), '#').c_str());
      os << line;
    }
  }
  return os.str();
}

std::string histogram_svg(const QualitySummary& s, const std::string& title) {
  const int pw = 420, ph = 220, cols = 2, margin = 50;
  const int n = static_cast<int>(s.histograms.size());
  const int rows = (n + cols - 1) / cols;
  const int W = cols * pw, H = rows * ph + 40;
  std::ostringstream os;
  auto esc = [](const std::string& t) {
    std::string r;
    for (char c : t) {
      if (c == '<')
        r += "&lt;";
      else if (c == '>')
        r += "&gt;";
      else if (c == '&')
        r += "&amp;";
      else
        r += c;
    }
    return r;
  };
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
     << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
     << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
     << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
     << "<text x=\"10\" y=\"22\" font-size=\"15\">" << esc(title) << " ("
     << s.elements << (s.tets ? " tets" : " hexes") << ")</text>\n";
  for (int i = 0; i < n; ++i) {
    const Histogram& h = s.histograms[static_cast<std::size_t>(i)];
    const int ox = (i % cols) * pw, oy = 40 + (i / cols) * ph;
    const double x0 = ox + margin, x1 = ox + pw - 15;
    const double y0 = oy + ph - 35, y1 = oy + 25;
    std::size_t peak = 1;
    for (auto c : h.bins) peak = std::max(peak, c);
    auto X = [&](double v) {
      return x0 + (v - h.lo) / (h.hi - h.lo) * (x1 - x0);
    };
    os << "<g>\n<text x=\"" << x0 << "\" y=\"" << oy + 16
       << "\" font-size=\"13\">" << esc(h.name)
       << (h.degenerate ? "  (degenerate: " + std::to_string(h.degenerate) + ")"
                        : "")
       << "</text>\n";
    if (h.has_range) {
      const double a = std::clamp(X(h.range.lo), x0, x1);
      const double b =
          std::clamp(std::isinf(h.range.hi) ? x1 : X(h.range.hi), x0, x1);
      if (b > a)
        os << "<rect x=\"" << a << "\" y=\"" << y1 << "\" width=\"" << b - a
           << "\" height=\"" << y0 - y1 << "\" fill=\"#dff3df\"/>\n";
    }
    const double bw = (x1 - x0) / static_cast<double>(h.bins.size());
    for (std::size_t b = 0; b < h.bins.size(); ++b) {
      const double hgt = (y0 - y1) * static_cast<double>(h.bins[b]) /
                         static_cast<double>(peak);
      if (h.bins[b] == 0) continue;
      os << "<rect x=\"" << x0 + bw * static_cast<double>(b) << "\" y=\""
         << y0 - hgt << "\" width=\"" << std::max(0.5, bw - 1) << "\" height=\""
         << hgt << "\" fill=\"#4a78b5\"><title>" << h.bins[b]
         << "</title></rect>\n";
    }
    os << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1
       << "\" y2=\"" << y0 << "\" stroke=\"black\"/>\n"
       << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x0
       << "\" y2=\"" << y1 << "\" stroke=\"black\"/>\n"
       << "<text x=\"" << x0 << "\" y=\"" << y0 + 14 << "\">" << fmt(h.lo)
       << "</text>\n<text x=\"" << x1 << "\" y=\"" << y0 + 14
       << "\" text-anchor=\"end\">" << fmt(h.hi) << "</text>\n"
       << "<text x=\"" << x0 - 4 << "\" y=\"" << y1 + 4
       << "\" text-anchor=\"end\">" << peak << "</text>\n"
       << "<text x=\"" << x0 - 4 << "\" y=\"" << y0
       << "\" text-anchor=\"end\">0</text>\n</g>\n";
  }
  os << "</svg>\n";
  return os.str();
}

namespace {
template <class T, std::size_t N>
void write_csv(const std::string& path, const std::vector<T>& q,
               const std::array<std::string_view, N>& names,
               const std::array<double T::*, N>& fields,
               const std::vector<std::int64_t>* ids) {
  if (ids && ids->size() != q.size())
    throw InvalidInput(path + ": " + std::to_string(ids->size()) + " ids for " +
                       std::to_string(q.size()) + " elements");
  AtomicWriter w(path);
  w << "id";
  for (auto n : names) w << ',' << n;
  w << '\n';
  for (std::size_t i = 0; i < q.size(); ++i) {
    w << (ids ? (*ids)[i] : static_cast<std::int64_t>(i) + 1);
    for (std::size_t k = 0; k < N; ++k) w << ',' << q[i].*fields[k];
    w << '\n';
  }
  w.commit();
}
}  // namespace

void write_quality_csv(const std::string& path,
                       const std::vector<HexQuality>& q,
                       const std::vector<std::int64_t>* ids) {
  write_csv(path, q, kHexMetricNames, kHexMetricFields, ids);
}
void write_quality_csv(const std::string& path,
                       const std::vector<TetQuality>& q,
                       const std::vector<std::int64_t>* ids) {
  write_csv(path, q, kTetMetricNames, kTetMetricFields, ids);
}

}  // namespace tthex
