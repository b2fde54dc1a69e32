// tthex -- per-element quality metrics (hex: Verdict set + thesis; tet:
// Verdict) and their evaluation over whole meshes.
//
// The Verdict metrics follow the definitions of Verdict's V_HexMetric.cpp and
// V_TetMetric.cpp (the library behind vtkMeshQuality), including their
// special cases: early returns on zero-length vectors, the 1e-30 / 1e30
// thresholds and the final fmin/fmax clamps. All metrics of a hex are
// computed in one pass over shared intermediate quantities.
#include "hexmesh/quality/metrics.h"

#include "core/hex_jacobian_detail.h"
#include "core/parallel.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

namespace tthex {

namespace {

using namespace detail;
inline Frame corner_frame(const HexPoints& x, int i) {
  Frame f;
  f.a = x[kNbr[i][0]] - x[i];
  f.b = x[kNbr[i][1]] - x[i];
  f.c = x[kNbr[i][2]] - x[i];
  f.det = det3(f.a, f.b, f.c);
  f.la = sq3(f.a);
  f.lb = sq3(f.b);
  f.lc = sq3(f.c);
  return f;
}

// Verdict's oddy_comp.
// inv_cbrt_det = det^(-1/3), so det^(4/3) = 1 / inv_cbrt_det^4.
inline double oddy_comp(const V& a, const V& b, const V& c, double det,
                        double inv_cbrt_det) {
  if (!(det > kVerdictMin)) return kVerdictMax;
  const double g11 = a.dot(a), g12 = a.dot(b), g13 = a.dot(c);
  const double g22 = b.dot(b), g23 = b.dot(c), g33 = c.dot(c);
  const double g2 = g11 * g11 + 2.0 * g12 * g12 + 2.0 * g13 * g13 + g22 * g22 +
                    2.0 * g23 * g23 + g33 * g33;
  const double j2 = g11 + g22 + g33;
  const double r2 = inv_cbrt_det * inv_cbrt_det;
  return (g2 - (1.0 / 3.0) * j2 * j2) * (r2 * r2);
}

// Verdict's condition_comp.
inline double condition_comp(const Frame& f) {
  if (f.det <= kVerdictMin) return kVerdictMax;
  const double t1 = f.la + f.lb + f.lc;
  const double t2 = f.a.cross(f.b).squaredNorm() +
                    f.b.cross(f.c).squaredNorm() + f.c.cross(f.a).squaredNorm();
  return std::sqrt(t1 * t2) / f.det;
}

void verdict_edge_metrics(const HexPoints& x, HexQuality& q) {
  double l2[12];
  for (int e = 0; e < 12; ++e)
    l2[e] = (x[kEdges[e][1]] - x[kEdges[e][0]]).squaredNorm();
  // edge ratio: Verdict takes the minimum over all 12 edges but (a quirk of
  // V_HexMetric.cpp, kept for equality with VTK) the maximum over edges 0-5.
  double m2 = l2[0], big2 = l2[0], min_len = std::sqrt(l2[0]);
  for (int e = 1; e < 12; ++e) {
    m2 = l2[e] < m2 ? l2[e] : m2;
    min_len = vmin(min_len, std::sqrt(l2[e]));
  }
  for (int e = 1; e < 6; ++e) big2 = l2[e] > big2 ? l2[e] : big2;
  if (m2 < kVerdictMin) {
    q.edge_ratio = kVerdictMax;
  } else {
    q.edge_ratio = fix_nan(clamp_v(std::sqrt(big2 / m2)));
  }
  double dmin = 0, dmax = 0;
  for (int d = 0; d < 4; ++d) {
    const double len = (x[kDiag[d][1]] - x[kDiag[d][0]]).norm();
    dmin = d == 0 ? len : vmin(dmin, len);
    dmax = d == 0 ? len : vmax(dmax, len);
  }
  q.stretch = fix_nan(clamp_v(std::sqrt(3.0) * safe_ratio(min_len, dmax)));
  q.diagonal = fix_nan(clamp_v(safe_ratio(dmin, dmax)));
}

void verdict_axes_metrics(const HexPoints& x, const Efg& e, HexQuality& q) {
  const double n1 = e.e1.norm(), n2 = e.e2.norm(), n3 = e.e3.norm();
  // skew
  if (n1 <= kVerdictMin || n2 <= kVerdictMin || n3 <= kVerdictMin) {
    q.skew = kVerdictMax;
  } else {
    const V u1 = e.e1 * (1.0 / n1), u2 = e.e2 * (1.0 / n2),
            u3 = e.e3 * (1.0 / n3);
    const double s = vmax(std::fabs(u1.dot(u2)),
                          vmax(std::fabs(u1.dot(u3)), std::fabs(u2.dot(u3))));
    q.skew = fix_nan(clamp_v(s));
  }
  // taper
  const V e12 = (x[0] + x[2] + x[4] + x[6]) - (x[1] + x[3] + x[5] + x[7]);
  const V e13 = (x[0] + x[3] + x[5] + x[6]) - (x[1] + x[2] + x[4] + x[7]);
  const V e23 = (x[0] + x[1] + x[6] + x[7]) - (x[2] + x[3] + x[4] + x[5]);
  const double t1 = std::fabs(safe_ratio(e12.norm(), vmin(n1, n2)));
  const double t2 = std::fabs(safe_ratio(e13.norm(), vmin(n1, n3)));
  const double t3 = std::fabs(safe_ratio(e23.norm(), vmin(n2, n3)));
  q.taper = fix_nan(clamp_v(vmax(t1, vmax(t2, t3))));
}

// Kerlick-Klopfer at the centroid (thesis eqs 2.5-2.8); scale-free, so the
// axes e1..e3 (= 8 J columns) serve as J.
void kerlick_klopfer(const Efg& e, HexQuality& q) {
  const V* col[3] = {&e.e1, &e.e2, &e.e3};
  double g[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) g[i][j] = col[i]->dot(*col[j]);
  const double gmax = std::max({g[0][0], g[1][1], g[2][2]});
  const double gmin = std::min({g[0][0], g[1][1], g[2][2]});
  if (!(gmin > 0) || !(gmax < HUGE_VAL)) {
    q.kk_aspect_ratio_max = kVerdictMax;
  } else {
    q.kk_aspect_ratio_max = fix_nan(vmin(std::sqrt(gmax / gmin), kVerdictMax));
  }
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  double amin = 180, amax = 0;
  for (const auto& p : pairs) {
    const double d = g[p[0]][p[0]] * g[p[1]][p[1]];
    double ang = 0;  // undefined (zero-length axis): worst value
    if (d > 0 && d < HUGE_VAL) {
      const double c = std::clamp(g[p[0]][p[1]] / std::sqrt(d), -1.0, 1.0);
      ang = std::acos(c) * kRadToDeg;
      if (std::isnan(ang)) ang = 0;
    }
    amin = std::min(amin, ang);
    amax = std::max(amax, ang);
  }
  q.kk_skew_min_deg = amin;
  q.kk_skew_max_deg = amax;
}

// hex_quality()'s steps.

// Jacobian, scaled Jacobian, shear, shape, condition and oddy: the
// principal axes e (det_c their determinant) and the 8 corner frames f.
void verdict_frame_metrics(const Efg& e, double det_c, const Frame (&f)[8],
                           HexQuality& q) {
  const double l1 = sq3(e.e1), l2 = sq3(e.e2), l3 = sq3(e.e3);
  double jac = kVerdictMax;
  if (det_c / 64.0 < jac) jac = det_c / 64.0;
  bool sj_degenerate =
      l1 <= kVerdictMin || l2 <= kVerdictMin || l3 <= kVerdictMin;
  double sj2 = kVerdictMax * kVerdictMax;  // squared, Verdict starts at 1e30
  {
    const double t = det_c * std::fabs(det_c) / ((l1 * l2) * l3);
    if (t < sj2) sj2 = t;
  }
  double oddy = 0;
  {
    const double cur = oddy_comp(e.e1, e.e2, e.e3, det_c,
                                 det_c > kVerdictMin ? inv_cbrt_pos(det_c) : 0);
    if (cur > oddy) oddy = cur;
  }
  double shear2 = 1.0, shape = 1.0, cond = 0;
  bool shear_zero = false, shape_zero = false;
  for (int i = 0; i < 8; ++i) {
    const Frame& c = f[i];
    if (c.det < jac) jac = c.det;
    const bool short_edge =
        c.la <= kVerdictMin || c.lb <= kVerdictMin || c.lc <= kVerdictMin;
    if (short_edge) {
      sj_degenerate = true;
      shear_zero = true;
    } else {
      const double t = c.det * std::fabs(c.det) / ((c.la * c.lb) * c.lc);
      if (t < sj2) sj2 = t;
      if (c.det < kVerdictMin)
        shear_zero = true;
      else
        shear2 = vmin(t, shear2);
    }
    const double cr = c.det > kVerdictMin ? inv_cbrt_pos(c.det) : 0;
    if (c.det > kVerdictMin) {
      const double s = 3 * (c.det * cr) / (c.la + c.lb + c.lc);  // det^(2/3)
      if (s < shape) shape = s;
    } else {
      shape_zero = true;
    }
    const double cur = oddy_comp(c.a, c.b, c.c, c.det, cr);
    if (cur > oddy) oddy = cur;
    const double cc = condition_comp(c);
    if (i == 0 || cc > cond) cond = cc;
  }
  q.jacobian = fix_nan(clamp_v(jac));
  q.scaled_jacobian =
      sj_degenerate ? kVerdictMax : fix_nan(clamp_v(unsquare(sj2)));
  double shear = unsquare(shear2);
  if (shear_zero || shear <= kVerdictMin) shear = 0;
  q.shear = fix_nan(clamp_v(shear), 0);
  if (shape_zero || shape <= kVerdictMin) shape = 0;
  q.shape = fix_nan(clamp_v(shape), 0);
  q.oddy = fix_nan(clamp_v(oddy));
  if (std::isnan(cond) || cond >= kVerdictMax)
    q.max_aspect_frobenius = kVerdictMax;
  else if (cond <= -kVerdictMax)
    q.max_aspect_frobenius = -kVerdictMax;
  else
    q.max_aspect_frobenius = cond / 3.0;
  q.condition = q.max_aspect_frobenius;
}

// Volume and distortion from the Gauss points, and the thesis's det J
// (centroid, Gauss points, corners) and DP.
void gauss_and_thesis_metrics(const HexPoints& x, double det_c,
                              const Frame (&f)[8], HexQuality& q) {
  double gd[8];
  gauss_dets(x, gd);
  double vol = 0, gmin = gd[0], gmin_prop = gd[0];
  for (int a = 0; a < 8; ++a) {
    vol += gd[a];
    if (gd[a] < gmin) gmin = gd[a];
    gmin_prop = nan_min(gmin_prop, gd[a]);
  }
  // corner det J = det(edge vectors) / 8 in [-1,1]^3 parameters
  double cmin = kVerdictMax, cmin_prop = f[0].det * 0.125;
  for (int i = 0; i < 8; ++i) {
    const double d = f[i].det * 0.125;
    if (d < cmin) cmin = d;
    cmin_prop = nan_min(cmin_prop, d);
  }
  q.volume = fix_nan(clamp_v(vol), -kVerdictMax);
  double dist = kVerdictMax;
  const double mj = std::min(gmin, cmin);
  if (std::fabs(vol) > 0.0) dist = mj / vol * 8.0;
  if (dist > kVerdictMax)
    dist = kVerdictMax;
  else if (dist < -kVerdictMax)
    dist = -kVerdictMax;
  q.distortion = fix_nan(dist);

  const double dc = det_c * (1.0 / 512.0);
  q.detj_centroid = fix_nan(clamp_v(dc), -kVerdictMax);
  q.detj_gauss_min = fix_nan(clamp_v(gmin_prop), -kVerdictMax);
  q.detj_corner_min = fix_nan(clamp_v(cmin_prop), -kVerdictMax);
  if (dc > 0 && !std::isnan(cmin_prop)) {
    q.dp = fix_nan(clamp_v(cmin_prop / dc), -kVerdictMax);
  } else {
    q.dp = -kVerdictMax;
  }
}

}  // namespace

HexQuality hex_quality(const HexPoints& x) {
  HexQuality q;
  const Efg e = principal_axes(x);
  Frame f[8];
  for (int i = 0; i < 8; ++i) f[i] = corner_frame(x, i);
  const double det_c = det3(e.e1, e.e2, e.e3);
  // ---- jacobian, scaled jacobian, shear, shape, condition, oddy ----------
  verdict_frame_metrics(e, det_c, f, q);
  // ---- skew, taper, edges, diagonals ---------------------------------------
  verdict_axes_metrics(x, e, q);
  verdict_edge_metrics(x, q);
  // ---- Gauss points: volume, distortion, thesis det J ----------------------
  gauss_and_thesis_metrics(x, det_c, f, q);
  kerlick_klopfer(e, q);
  return q;
}

bool hex_valid_reported(const HexPoints& x, double* min_detj) {
  // not inverted: hex_min_detj_reported() is is_inverted()'s test (and > 0
  // implies det J > 0 at the centroid); then DP > 0 as hex_quality()
  // computes dp
  const Efg e = principal_axes(x);
  const double dc = det3(e.e1, e.e2, e.e3) * (1.0 / 512.0);
  const double d = min_detj_reported(x, dc);
  if (min_detj) *min_detj = d;
  if (!(d > 0)) return false;
  double cmin_prop = corner_frame(x, 0).det * 0.125;
  for (int i = 1; i < 8; ++i)
    cmin_prop = nan_min(cmin_prop, corner_frame(x, i).det * 0.125);
  return !std::isnan(cmin_prop) &&
         fix_nan(clamp_v(cmin_prop / dc), -kVerdictMax) > 0;
}

// ---- tets
// ---------------------------------------------------------------------

TetQuality tet_quality(const Point& p0, const Point& p1, const Point& p2,
                       const Point& p3) {
  TetQuality q;
  // volume: Verdict's tet_volume, side3 . (side2 x side0) / 6
  const V side0 = p1 - p0, side1 = p2 - p1, side2 = p0 - p2;
  const V side3 = p3 - p0, side4 = p3 - p1, side5 = p3 - p2;
  const double jac = side3.dot(side2.cross(side0));
  const double vol = jac / 6.0;
  q.volume = fix_nan(vol, -kVerdictMax);

  // aspect ratio: hmax (A+B+C+D) sqrt6/12 / |det|
  {
    const V ab = p1 - p0, ac = p2 - p0, ad = p3 - p0;
    const double det = ab.dot(ac.cross(ad));
    if (!(std::fabs(det) >= kVerdictMin)) {
      q.aspect_ratio = kVerdictMax;
    } else {
      const V bc = p2 - p1, bd = p3 - p1, cd = p3 - p2;
      const double hm = std::sqrt(
          std::max({ab.squaredNorm(), bc.squaredNorm(), ac.squaredNorm(),
                    ad.squaredNorm(), bd.squaredNorm(), cd.squaredNorm()}));
      const double area = ab.cross(bc).norm() + ab.cross(ad).norm() +
                          ac.cross(ad).norm() + bc.cross(cd).norm();
      q.aspect_ratio =
          fix_range((std::sqrt(6.0) / 12.0 * hm * area / std::fabs(det)));
    }
  }
  // radius ratio: CR / (3 IR)
  {
    const V num = side3.squaredNorm() * side2.cross(side0) +
                  side2.squaredNorm() * side3.cross(side0) +
                  side0.squaredNorm() * side3.cross(side2);
    const double area =
        (side2.cross(side0).norm() + side3.cross(side0).norm() +
         side4.cross(side1).norm() + side3.cross(side2).norm()) *
        0.5;
    if (!(std::fabs(vol) >= kVerdictMin)) {
      q.radius_ratio = kVerdictMax;
    } else {
      q.radius_ratio = fix_range((num.norm() * area / (108 * vol * vol)));
    }
  }
  // minimum (non-oriented) dihedral angle
  {
    const V ab = p1 - p0, ad = p3 - p0, bc = p2 - p1, cd = p3 - p2;
    const V abc = ab.cross(bc), abd = ab.cross(ad), acd = ad.cross(cd),
            bcd = bc.cross(cd);
    const double nabc = abc.norm(), nabd = abd.norm(), nacd = acd.norm(),
                 nbcd = bcd.norm();
    double a = std::acos(abc.dot(abd) / (nabc * nabd));
    const double others[5] = {std::acos(abc.dot(acd) / (nabc * nacd)),
                              std::acos(abc.dot(bcd) / (nabc * nbcd)),
                              std::acos(abd.dot(acd) / (nabd * nacd)),
                              std::acos(abd.dot(bcd) / (nabd * nbcd)),
                              std::acos(acd.dot(bcd) / (nacd * nbcd))};
    for (double o : others) a = a < o ? a : o;
    q.min_dihedral_deg = fix_range((a * kRadToDeg));
  }
  // scaled jacobian
  {
    const double l0 = side0.squaredNorm(), l1 = side1.squaredNorm(),
                 l2 = side2.squaredNorm(), l3 = side3.squaredNorm(),
                 l4 = side4.squaredNorm(), l5 = side5.squaredNorm();
    const double prods[4] = {l0 * l2 * l3, l0 * l1 * l4, l1 * l2 * l5,
                             l3 * l4 * l5};
    int w = 0;
    for (int i = 1; i < 4; ++i)
      if (prods[i] > prods[w]) w = i;
    double lp = std::sqrt(prods[w]);
    if (lp < std::fabs(jac)) lp = std::fabs(jac);
    if (!(lp >= kVerdictMin)) {
      q.scaled_jacobian = kVerdictMax;
    } else {
      q.scaled_jacobian = fix_range(std::sqrt(2.0) * jac / lp);
    }
  }
  return q;
}

// ---- meshes
// ---------------------------------------------------------------------

namespace {

// Cells per block at least: below this a block costs more than it saves.
constexpr std::size_t kMinBlock = 4096;

std::vector<CellId> live_cells(const HexMesh& m) {
  std::vector<CellId> ids;
  ids.reserve(m.num_cells());
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c))) ids.push_back(CellId(c));
  return ids;
}

}  // namespace

// Applies f(row, points) to every live cell, rows in cell-id order.
template <class F>
void for_live_cells(const HexMesh& m, unsigned threads, F&& f) {
  if (m.num_cells() == m.num_cell_slots()) {  // no dead cells: row = id
    parallel_blocks(m.num_cells(), threads, kMinBlock,
                    [&](std::size_t lo, std::size_t hi) {
                      for (std::size_t i = lo; i < hi; ++i)
                        f(i, m.cell_points(CellId(i)));
                    });
    return;
  }
  const std::vector<CellId> ids = live_cells(m);
  parallel_blocks(ids.size(), threads, kMinBlock,
                  [&](std::size_t lo, std::size_t hi) {
                    for (std::size_t i = lo; i < hi; ++i)
                      f(i, m.cell_points(ids[i]));
                  });
}

std::vector<HexQuality> compute_quality(const HexMesh& m,
                                        const QualityOptions& opt) {
  std::vector<HexQuality> out(m.num_cells());
  for_live_cells(m, opt.threads, [&](std::size_t i, const HexPoints& x) {
    out[i] = hex_quality(x);
  });
  return out;
}

void for_each_hex_quality(
    const HexMesh& m, const QualityOptions& opt,
    const std::function<void(std::size_t, const HexQuality&)>& f) {
  for_live_cells(m, opt.threads, [&](std::size_t i, const HexPoints& x) {
    f(i, hex_quality(x));
  });
}

std::vector<double> compute_scaled_jacobian(const HexMesh& m,
                                            const QualityOptions& opt) {
  std::vector<double> out(m.num_cells());
  std::vector<CellId> ids;
  const bool dense = m.num_cells() == m.num_cell_slots();
  if (!dense) ids = live_cells(m);
  auto cell = [&](std::size_t i) { return dense ? CellId(i) : ids[i]; };
  parallel_blocks(out.size(), opt.threads, kMinBlock,
                  [&](std::size_t lo, std::size_t hi) {
                    double x[8][3][kSjLanes], r[kSjLanes];
                    std::size_t i = lo;
                    for (; i + kSjLanes <= hi; i += kSjLanes) {
                      for (int l = 0; l < kSjLanes; ++l) {
                        const HexCorners& c =
                            m.corners(cell(i + static_cast<std::size_t>(l)));
                        for (int a = 0; a < 8; ++a) {
                          const Point& p = m.point(c[a]);
                          x[a][0][l] = p.x();
                          x[a][1][l] = p.y();
                          x[a][2][l] = p.z();
                        }
                      }
                      sj_batch(x, r);
                      for (int l = 0; l < kSjLanes; ++l)
                        out[i + static_cast<std::size_t>(l)] = r[l];
                    }
                    for (; i < hi; ++i)
                      out[i] = hex_scaled_jacobian(m.cell_points(cell(i)));
                  });
  return out;
}

std::vector<TetQuality> compute_quality(const TetMesh& m,
                                        const QualityOptions& opt) {
  std::vector<TetQuality> out(m.num_tets());
  parallel_blocks(out.size(), opt.threads, kMinBlock,
                  [&](std::size_t lo, std::size_t hi) {
                    for (std::size_t i = lo; i < hi; ++i) {
                      const auto& t = m.tet(TetId(i));
                      out[i] = tet_quality(m.point(t[0]), m.point(t[1]),
                                           m.point(t[2]), m.point(t[3]));
                    }
                  });
  return out;
}

std::vector<CellField> quality_cell_fields(const std::vector<HexQuality>& q) {
  std::vector<CellField> f(kHexMetricCount);
  for (std::size_t k = 0; k < kHexMetricCount; ++k) {
    f[k].name = std::string(kHexMetricNames[k]);
    f[k].values.resize(q.size());
    for (std::size_t i = 0; i < q.size(); ++i)
      f[k].values[i] = q[i].*kHexMetricFields[k];
  }
  return f;
}

std::vector<CellField> quality_cell_fields(const HexMesh& m,
                                           const QualityOptions& opt) {
  return quality_cell_fields(compute_quality(m, opt));
}

std::vector<CellField> quality_cell_fields(const std::vector<TetQuality>& q) {
  std::vector<CellField> f(kTetMetricCount);
  for (std::size_t k = 0; k < kTetMetricCount; ++k) {
    f[k].name = std::string(kTetMetricNames[k]);
    f[k].values.resize(q.size());
    for (std::size_t i = 0; i < q.size(); ++i)
      f[k].values[i] = q[i].*kTetMetricFields[k];
  }
  return f;
}

}  // namespace tthex
