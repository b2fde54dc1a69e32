#include "hexmesh/dice.h"

#include "core/error.h"
#include "core/hex_jacobian.h"
#include "core/predicates.h"
#include "core/progress.h"
#include "core/unique_keys.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

namespace tthex {

namespace {

// Verdict's corner frames (core/hex_jacobian_detail.h): at corner i the
// edges to kNbr[i].
constexpr int kNbr[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                            {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

// The index of local tet edge (i, j) in kTetEdge.
constexpr int tet_edge(int i, int j) {
  if (i > j) std::swap(i, j);
  return i == 0 ? j - 1 : (i == 1 ? j + 1 : 5);
}
// Local face k is the face opposite to vertex k.
// Even permutations starting at each vertex.
constexpr int kEven[4][4] = {
    {0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};

// ---- centroid placement by shape (thesis footnote 5) ----------------------
//
// In each of a tet's 4 hexes the centroid T is corner 6. Of the 9 terms of
// Verdict's scaled Jacobian (core/hex_jacobian_detail.h: the principal axes
// and the frames at the 8 corners, frame i = edges to kNbr[i]) T enters 5:
// the principal axes (each has +x6), the frame at 6 (edges to 5, 7, 2) and
// one edge of the frames at 2, 5 and 7. The frames at 0, 1, 3, 4 do not depend
// on T. Each term is det(u,v,w) / sqrt(|u|^2 |v|^2 |w|^2) with every vector an
// affine function p + s T, s in {-1, 0, 1}.
struct SjTerm {
  Point p[3];
  double s[3];
};
constexpr int kShapeTerms = 20;  // 5 per hex

class CentroidObjective {
 public:
  //! x: the tet's 4 hexes; corner 6 (the centroid) is not read.
  explicit CentroidObjective(const std::array<HexPoints, 4>& x) {
    int k = 0;
    for (const HexPoints& h : x) {
      // principal axes without x6 (sj_kernel's e1, e2, e3)
      terms_[k++] = {{(h[1] + h[2] + h[5]) - (h[0] + h[3] + h[4] + h[7]),
                      (h[2] + h[3] + h[7]) - (h[0] + h[1] + h[4] + h[5]),
                      (h[4] + h[5] + h[7]) - (h[0] + h[1] + h[2] + h[3])},
                     {1, 1, 1}};
      terms_[k++] = {{h[5], h[7], h[2]}, {-1, -1, -1}};              // corner 6
      terms_[k++] = {{h[3] - h[2], h[1] - h[2], -h[2]}, {0, 0, 1}};  // 2
      terms_[k++] = {{h[4] - h[5], -h[5], h[1] - h[5]}, {0, 1, 0}};  // 5
      terms_[k++] = {{-h[7], h[4] - h[7], h[3] - h[7]}, {1, 0, 0}};  // 7
    }
    for (int i = 0; i < 4; ++i) {
      double m = std::numeric_limits<double>::infinity();
      for (int a : {0, 1, 3, 4}) {
        const HexPoints& h = x[static_cast<std::size_t>(i)];
        const SjTerm q = {
            {h[kNbr[a][0]] - h[a], h[kNbr[a][1]] - h[a], h[kNbr[a][2]] - h[a]},
            {0, 0, 0}};
        m = std::min(m, term(q, Point::Zero(), nullptr));
      }
      cap_[i] = m;
    }
  }

  //! True when in every hex some fixed term (corners 0, 1, 3, 4) is at or
  //! below every term that T enters: then no move of T can raise any hex's
  //! scaled Jacobian.
  [[nodiscard]] bool all_capped(const double (&v)[kShapeTerms]) const {
    for (int i = 0; i < 4; ++i)
      for (int k = 5 * i; k < 5 * i + 5; ++k)
        if (v[k] < cap_[i]) return false;
    return true;
  }

  //! Smallest term at T.
  [[nodiscard]] double value(const Point& t) const {
    double m = std::numeric_limits<double>::infinity();
    for (const SjTerm& q : terms_) m = std::min(m, term(q, t, nullptr));
    return m;
  }

  //! Every term and its gradient at T; returns the smallest.
  double evaluate(const Point& t, double (&v)[kShapeTerms],
                  Point (&g)[kShapeTerms]) const {
    double m = std::numeric_limits<double>::infinity();
    for (int i = 0; i < kShapeTerms; ++i) {
      v[i] = term(terms_[i], t, &g[i]);
      m = std::min(m, v[i]);
    }
    return m;
  }

 private:
  static double term(const SjTerm& q, const Point& t, Point* grad) {
    const Point u[3] = {q.p[0] + q.s[0] * t, q.p[1] + q.s[1] * t,
                        q.p[2] + q.s[2] * t};
    const double l[3] = {u[0].squaredNorm(), u[1].squaredNorm(),
                         u[2].squaredNorm()};
    const double len = std::sqrt((l[0] * l[1]) * l[2]);
    const Point d[3] = {u[1].cross(u[2]), u[2].cross(u[0]), u[0].cross(u[1])};
    const double det = u[0].dot(d[0]);
    if (!(len > kVerdictMin) || !std::isfinite(det)) {
      if (grad) *grad = Point::Zero();
      return -std::numeric_limits<double>::infinity();
    }
    const double val = det / len;
    if (grad) {
      Point g = Point::Zero();
      for (int k = 0; k < 3; ++k)
        if (q.s[k] != 0) g += q.s[k] * (d[k] / len - (val / l[k]) * u[k]);
      *grad = g;
    }
    return val;
  }

  std::array<SjTerm, kShapeTerms> terms_;
  double cap_[4];  //!< per hex: smallest term that does not depend on T
};

//! Minimum-norm point of the convex hull of g[i], i in idx: the steepest
//! ascent direction d of min_i g_i . d. Exact for up to 5 points (the
//! projections of the origin onto every vertex, edge and triangle; the
//! nearest one that satisfies the optimality condition d . g_i >= d . d for
//! all i; zero if the origin is inside the hull), else approximate
//! (Gilbert's algorithm).
Point min_norm_point(const Point (&g)[kShapeTerms], const int* idx, int n) {
  auto optimal = [&](const Point& d) {
    const double dd = d.squaredNorm(), tol = 1e-12 * dd;
    for (int k = 0; k < n; ++k)
      if (d.dot(g[idx[k]]) < dd - tol) return false;
    return true;
  };
  if (n <= 5) {
    Point best = Point::Zero();
    double best2 = std::numeric_limits<double>::infinity();
    auto consider = [&](const Point& d) {
      const double d2 = d.squaredNorm();
      if (d2 < best2 && optimal(d)) best = d, best2 = d2;
    };
    for (int i = 0; i < n; ++i) {
      const Point& a = g[idx[i]];
      consider(a);
      for (int j = i + 1; j < n; ++j) {
        const Point e = g[idx[j]] - a;
        const double ee = e.squaredNorm();
        if (!(ee > 0)) continue;
        const double l = -a.dot(e) / ee;
        if (l > 0 && l < 1) consider(a + l * e);
        for (int k = j + 1; k < n; ++k) {
          const Point f = g[idx[k]] - a;
          // minimise |a + s e + t f|^2: the 2x2 normal equations
          const double ef = e.dot(f), ff = f.squaredNorm();
          const double det = ee * ff - ef * ef;
          if (!(det > 1e-14 * ee * ff)) continue;
          const double ae = a.dot(e), af = a.dot(f);
          const double s1 = (-ae * ff + af * ef) / det;
          const double t1 = (-af * ee + ae * ef) / det;
          if (s1 > 0 && t1 > 0 && s1 + t1 < 1) consider(a + s1 * e + t1 * f);
        }
      }
    }
    return best;  // zero: the origin is in the hull (or no candidate held)
  }
  Point x = g[idx[0]];
  for (int it = 0; it < 32; ++it) {
    int j = idx[0];
    double low = x.dot(g[j]);
    for (int k = 1; k < n; ++k) {
      const double d = x.dot(g[idx[k]]);
      if (d < low) low = d, j = idx[k];
    }
    const double xx = x.squaredNorm();
    const double gap = xx - low;
    if (gap <= 1e-10 * xx) break;
    const Point step = g[j] - x;
    const double s2 = step.squaredNorm();
    if (!(s2 > 0)) break;
    x += std::min(1.0, gap / s2) * step;
  }
  return x;
}

//! Strictly inside the tet v (positively oriented), in floating point.
bool inside_approx(const Point (&v)[4], const Point& t) {
  return tet_volume(t, v[1], v[2], v[3]) > 0 &&
         tet_volume(v[0], t, v[2], v[3]) > 0 &&
         tet_volume(v[0], v[1], t, v[3]) > 0 &&
         tet_volume(v[0], v[1], v[2], t) > 0;
}

//! CentroidPlacement::shape for one tet: vertices v, its 4 hexes x (corner 6
//! not read), centre of volume c. A max-min ascent: the steepest ascent
//! direction of the terms within delta of the smallest, a backtracking step
//! that must raise the smallest term, delta shrunk where stationary.
Point shape_centroid(const Point (&v)[4], std::array<HexPoints, 4> x,
                     const Point& c) {
  const CentroidObjective obj(x);
  // length scale: the centre's distance to the nearest face plane
  double r = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 4; ++f) {
    const Point& a = v[(f + 1) % 4];
    const Point n = (v[(f + 2) % 4] - a).cross(v[(f + 3) % 4] - a);
    const double nn = n.norm();
    if (nn > 0) r = std::min(r, std::abs(n.dot(c - a)) / nn);
  }
  if (!(r > 0) || !std::isfinite(r)) return c;

  double val[kShapeTerms];
  Point grad[kShapeTerms];
  int active[kShapeTerms];
  Point t = c;
  const double f0 = obj.value(c);
  double f = f0;
  double h = 0.25 * r, delta = 0.05;
  const double h_min = 1e-7 * r, h_max = 2 * r;
  // 8 ascent steps: on the samples' tets more gain under 1e-3 in mean SJ
  for (int it = 0; it < 8 && h > h_min; ++it) {
    f = obj.evaluate(t, val, grad);
    if (obj.all_capped(val)) break;  // nothing left to gain
    int n = 0;
    for (int i = 0; i < kShapeTerms; ++i)
      if (val[i] <= f + delta) active[n++] = i;
    const Point d = min_norm_point(grad, active, n);
    double slope = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) slope = std::min(slope, d.dot(grad[active[k]]));
    if (!(slope > 0)) {  // stationary within delta: look closer
      if (delta < 1e-4) break;
      delta *= 0.25;
      continue;
    }
    const Point dir = d / d.norm();
    // backtracking: the first of h, h/2, h/4, h/8 that raises the minimum;
    // a full step that succeeds doubles h for the next iteration
    bool moved = false, converged = false;
    for (int ls = 0; ls < 4; ++ls) {
      const Point tn = t + h * dir;
      if (inside_approx(v, tn)) {
        const double fn = obj.value(tn);
        if (fn > f) {
          converged = fn - f < 1e-4;  // in scaled Jacobian
          t = tn;
          f = fn;
          moved = true;
          if (ls == 0) h = std::min(2 * h, h_max);
          break;
        }
      }
      h *= 0.5;
    }
    if (converged) break;
    if (!moved) delta = std::max(delta * 0.25, 1e-6);
  }
  if (!(f > f0 + 1e-9)) return c;

  // Keep t only if it is strictly inside (exact), inverts nothing, and does
  // not lower the smallest scaled Jacobian of the 4 hexes.
  for (int k = 0; k < 4; ++k) {
    Point w[4] = {v[0], v[1], v[2], v[3]};
    w[k] = t;
    if (orient3d(w[0], w[1], w[2], w[3]) <= 0) return c;
  }
  double sj_c = kVerdictMax, sj_t = kVerdictMax;
  for (HexPoints& h4 : x) {
    h4[6] = c;
    sj_c = std::min(sj_c, hex_scaled_jacobian(h4));
    h4[6] = t;
    sj_t = std::min(sj_t, hex_scaled_jacobian(h4));
    if (!(min_detj_centroid_gauss(h4) > 0)) return c;
  }
  return sj_t >= sj_c ? t : c;
}

// dice()'s steps, in its order.

// Node ids and positive orientation (exact predicate) of every tet.
void validate_tets(const TetMesh& tm) {
  const std::size_t nv = tm.num_nodes();
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  const auto& pts = tm.points();
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    for (int i = 0; i < 4; ++i)
      if (!c[i].is_valid() || c[i].idx() >= nv)
        throw InvalidInput("tet " + std::to_string(t + 1) +
                           " references missing node " +
                           std::to_string(c[i].idx() + 1));
    const int o = orient3d(pts[c[0].idx()], pts[c[1].idx()], pts[c[2].idx()],
                           pts[c[3].idx()]);
    if (o <= 0)
      throw InvalidInput("tet " + std::to_string(t + 1) +
                         (o == 0 ? " is flat (zero volume)"
                                 : " is inverted (negative volume)") +
                         "; repair the tet mesh before dicing");
  }
}

// The unique edges and faces of the tets: edge_id[6 t + le], face_id[4 t +
// lf] their numbers; ne, nf how many. Node ids of the diced mesh: the tet
// nodes, then a midedge node per edge, a midface node per face and a
// centroid per tet.
struct Numbering {
  std::vector<std::uint32_t> edge_id, face_id;
  std::uint32_t ne = 0, nf = 0;
  std::uint32_t first_edge = 0, first_face = 0, first_cent = 0;
};

Numbering number_edges_and_faces(const TetMesh& tm) {
  const std::size_t nv = tm.num_nodes();
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  Numbering n;
  n.ne = number_unique(
      nt * 6, nv,
      [&](std::size_t i) {
        return tet_edge_key(tets[i / 6], static_cast<int>(i % 6));
      },
      n.edge_id);
  n.nf = number_unique(
      nt * 4, nv,
      [&](std::size_t i) {
        const auto& c = tets[i / 4];
        const int lf = static_cast<int>(i % 4);
        std::uint32_t v[3];
        int k = 0;
        for (int j = 0; j < 4; ++j)
          if (j != lf) v[k++] = c[j].idx();
        std::sort(v, v + 3);
        return std::pair<std::uint32_t, std::uint64_t>(
            v[0], (std::uint64_t(v[1]) << 32) | v[2]);
      },
      n.face_id);
  n.first_edge = static_cast<std::uint32_t>(nv);
  n.first_face = n.first_edge + n.ne;
  n.first_cent = n.first_face + n.nf;
  return n;
}

// The midedge and midface nodes. Node positions: first occurrence of each
// edge/face decides it (the midpoint / centroid is the same from every tet,
// up to summation order; we compute it once so shared nodes are exact).
void add_mid_nodes(const TetMesh& tm, const Numbering& n, HexMesh& hm) {
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  const auto& pts = tm.points();
  const std::uint32_t ne = n.ne, nf = n.nf;
  std::vector<Point> mid(ne + nf);
  std::vector<std::uint8_t> done(ne + nf, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    for (int le = 0; le < 6; ++le) {
      const std::uint32_t e = n.edge_id[t * 6 + le];
      if (done[e]) continue;
      done[e] = 1;
      mid[e] =
          0.5 * (pts[c[kTetEdge[le][0]].idx()] + pts[c[kTetEdge[le][1]].idx()]);
    }
    for (int lf = 0; lf < 4; ++lf) {
      const std::uint32_t f = ne + n.face_id[t * 4 + lf];
      if (done[f]) continue;
      done[f] = 1;
      // sum in sorted-id order so every tet computes the same value
      std::uint32_t v[3];
      int k = 0;
      for (int j = 0; j < 4; ++j)
        if (j != lf) v[k++] = c[j].idx();
      std::sort(v, v + 3);
      // as v0 + ((v1 - v0) + (v2 - v0)) / 3: a coordinate that the three
      // vertices share comes out exactly (an axis-aligned face's centroid
      // stays exactly in its plane, so smoothing can slide the nodes there;
      // (a + b + c) / 3 rounds z = -0.1 to -0.10000000000000002)
      const Point& p0 = pts[v[0]];
      mid[f] = p0 + ((pts[v[1]] - p0) + (pts[v[2]] - p0)) / 3.0;
    }
  }
  for (const auto& p : mid) hm.add_node(p);
}

// The centroid nodes, at the centres of volume or placed by shape.
void add_centroids(const TetMesh& tm, const Numbering& n, bool by_shape,
                   HexMesh& hm) {
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  const auto& pts = tm.points();
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& c = tets[t];
    const Point centre = 0.25 * (pts[c[0].idx()] + pts[c[1].idx()] +
                                 pts[c[2].idx()] + pts[c[3].idx()]);
    if (!by_shape) {
      hm.add_node(centre);
      continue;
    }
    // the 4 hexes as in add_hexes(), from the nodes' stored positions
    const Point v[4] = {pts[c[0].idx()], pts[c[1].idx()], pts[c[2].idx()],
                        pts[c[3].idx()]};
    auto E = [&](int i, int j) {
      return hm.point(NodeId(n.first_edge + n.edge_id[t * 6 + tet_edge(i, j)]));
    };
    auto F = [&](int i, int j, int k) {
      return hm.point(
          NodeId(n.first_face + n.face_id[t * 4 + (6 - i - j - k)]));
    };
    std::array<HexPoints, 4> x;
    for (int k = 0; k < 4; ++k) {
      const int a = kEven[k][0], b = kEven[k][1], cc = kEven[k][2],
                d = kEven[k][3];
      x[k] = {v[a],    E(a, b),    F(a, b, cc), E(a, cc),
              E(a, d), F(a, b, d), centre,      F(a, cc, d)};
    }
    hm.add_node(shape_centroid(v, x, centre));
  }
}

// The 4 hexes of every tet.
void add_hexes(const TetMesh& tm, const Numbering& n, HexMesh& hm) {
  const std::size_t nt = tm.num_tets();
  const auto& tets = tm.tets();
  Progress progress("dicing", nt);
  for (std::size_t t = 0; t < nt; ++t) {
    progress.tick(t);
    const auto& c = tets[t];
    const int mat = tm.material(TetId(t));
    auto E = [&](int i, int j) {
      return NodeId(n.first_edge + n.edge_id[t * 6 + tet_edge(i, j)]);
    };
    // face through i,j,k = local face opposite the 4th vertex
    auto F = [&](int i, int j, int k) {
      return NodeId(n.first_face + n.face_id[t * 4 + (6 - i - j - k)]);
    };
    const NodeId centroid(n.first_cent + t);
    for (int v = 0; v < 4; ++v) {
      const int a = kEven[v][0], b = kEven[v][1], cc = kEven[v][2],
                d = kEven[v][3];
      hm.add_hex({c[a], E(a, b), F(a, b, cc), E(a, cc), E(a, d), F(a, b, d),
                  centroid, F(a, cc, d)},
                 mat);
    }
  }
  progress.finish();
}

}  // namespace

const char* to_string(CentroidPlacement p) {
  return p == CentroidPlacement::shape ? "shape" : "volume";
}

CentroidPlacement parse_centroid_placement(std::string_view name) {
  for (CentroidPlacement p :
       {CentroidPlacement::volume, CentroidPlacement::shape})
    if (name == to_string(p)) return p;
  throw InvalidInput("unknown centroid placement '" + std::string(name) +
                     "' (use volume or shape)");
}

HexMesh dice(const TetMesh& tm, const DiceOptions& opt, DiceStats* stats) {
  const std::size_t nv = tm.num_nodes();
  const std::size_t nt = tm.num_tets();
  validate_tets(tm);
  const Numbering n = number_edges_and_faces(tm);
  HexMesh hm;
  const std::size_t n_nodes = nv + n.ne + n.nf + nt;
  if (n_nodes >= NodeId::kInvalid || nt * 4 >= CellId::kInvalid)
    throw InvalidInput("tet mesh too large to dice (" + std::to_string(nt) +
                       " tets)");
  hm.reserve(n_nodes, nt * 4);
  for (std::size_t v = 0; v < nv; ++v) hm.add_node(tm.points()[v]);
  add_mid_nodes(tm, n, hm);
  add_centroids(tm, n, opt.centroid == CentroidPlacement::shape, hm);
  add_hexes(tm, n, hm);
  hm.material_names() = tm.material_names();
  if (stats) *stats = {nv, n.ne, n.nf, nt};
  if (opt.build_adjacency) hm.build_adjacency();
  return hm;
}

}  // namespace tthex
