// tthex -- smoothing driver, the optimisation-based smoother/untangler, and
// the report.
#include "hexmesh/smooth/smooth.h"

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/reference_hex.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth_detail.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

namespace tthex {

using namespace smooth_detail;

double smooth_detail::sj_corner(const Mat3& A, Mat3* g) {
  const Point c0 = A.col(0), c1 = A.col(1), c2 = A.col(2);
  const double l0 = c0.squaredNorm(), l1 = c1.squaredNorm(),
               l2 = c2.squaredNorm();
  if (!(l0 > 0 && l1 > 0 && l2 > 0)) return -1;
  const double inv = 1.0 / std::sqrt(l0 * l1 * l2);
  const Point x12 = c1.cross(c2);
  const double det = c0.dot(x12);
  const double sj = det * inv;
  if (g) {
    g->col(0) = x12 * inv - (sj / l0) * c0;
    g->col(1) = c2.cross(c0) * inv - (sj / l1) * c1;
    g->col(2) = c0.cross(c1) * inv - (sj / l2) * c2;
  }
  return sj;
}

std::string_view to_string(SmoothMethod m) {
  switch (m) {
    case SmoothMethod::iso:
      return "iso";
    case SmoothMethod::skew:
      return "skew";
    case SmoothMethod::ar:
      return "ar";
    case SmoothMethod::thesis:
      return "thesis";
    case SmoothMethod::opt:
      return "opt";
    case SmoothMethod::cond:
      return "cond";
  }
  return "?";
}

SmoothMethod parse_smooth_method(std::string_view n) {
  for (SmoothMethod m :
       {SmoothMethod::iso, SmoothMethod::skew, SmoothMethod::ar,
        SmoothMethod::thesis, SmoothMethod::opt, SmoothMethod::cond})
    if (n == to_string(m)) return m;
  throw InvalidInput("unknown smoothing method '" + std::string(n) +
                     "' (use iso, skew, ar, thesis, opt or cond)");
}

SmoothQuality smooth_quality(const HexMesh& m, unsigned threads) {
  // Per cell only what the summary sums (17 bytes, not HexQuality's 168):
  // the report after smoothing runs at the run's memory peak. The sums run
  // in row order afterwards, so they do not depend on the thread count.
  enum : std::uint8_t { kInverted = 1, kDp = 2, kOutside = 4 };
  const std::size_t cells = m.num_cells();
  std::vector<double> sj(cells), vol(cells);
  std::vector<std::uint8_t> flag(cells);
  for_each_hex_quality(
      m, {.threads = threads}, [&](std::size_t i, const HexQuality& h) {
        sj[i] = h.scaled_jacobian;
        vol[i] = h.volume;
        const bool dp = is_dp_nonpositive(h);
        flag[i] = static_cast<std::uint8_t>(
            (is_inverted(h) ? kInverted : 0) | (dp ? kDp : 0) |
            (dp || outside_thesis_aspect(h) || outside_thesis_skew(h) ? kOutside
                                                                      : 0));
      });
  SmoothQuality r;
  r.elements = cells;
  if (cells == 0) return r;
  r.min_scaled_jacobian = std::numeric_limits<double>::infinity();
  double sum = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    r.min_scaled_jacobian = std::min(r.min_scaled_jacobian, sj[i]);
    sum += sj[i];
    if (flag[i] & kInverted) ++r.inverted;
    if (flag[i] & kDp) ++r.dp_nonpositive;
    if (flag[i] & kOutside) ++r.outside_tolerance;
    if (sj[i] < 0.2) ++r.scaled_jacobian_below_0_2;
    r.volume += vol[i];
  }
  const double n = static_cast<double>(cells);
  r.mean_scaled_jacobian = sum / n;
  r.dp_nonpositive_pct = 100.0 * static_cast<double>(r.dp_nonpositive) / n;
  r.outside_tolerance_pct =
      100.0 * static_cast<double>(r.outside_tolerance) / n;
  return r;
}

namespace {

// ---- the optimiser ----------------------------------------------------------
//
// Per node, minimise E(p) = sum over the incident hexes' corner matrices A
// that depend on p (the node's own corner and its three edge neighbours) of
// kappa(A)^2 / 9 = |A|^2 |A^-1|^2 / 9 (1 for a cube corner, +inf when
// det A <= 0): the squared corner condition number of Mesquite's and Cubit's
// condition-number smoothers. It is a barrier: it grows without bound as any
// corner flattens, so it improves the worst corners first. Steepest descent
// with a backtracking line search (projected onto the node's plane/line);
// every accepted step goes through the guarded move.
//
// Untangling: when a touched hex is invalid, first maximise U(p) = the
// smallest det J (centroid, Gauss points, corners) over the incident hexes,
// by a numeric gradient and a line search, then continue as above.

struct PatchCell {
  HexPoints x;
  int a;  // the node's corner
  CellId c;
  // opt: sum of exp(-beta sj) over the 4 corners that do not depend on the
  // node (they are constant while it moves)
  double fixed_exp = 0;
  // opt: exp(-beta sj) of the 4 corners that do depend on it (the node's
  // own, then its edge neighbours along r, s, t): at the node's position
  // (cur, when the patch's weights_ok) and at the last point evaluated
  // without a gradient (trial)
  std::array<double, 4> cur{};
  mutable std::array<double, 4> trial{};
};

struct Patch {
  std::vector<PatchCell> cells;
  double len = 0;       // shortest edge at the node
  double min_len2 = 0;  // opt: no edge at the node may get shorter (squared)
  bool tangled = false;
  bool weights_ok = false;  // every cell's cur is exact (the engine's cache)
};

// kappa^2/9 of corner b and, if g, the gradient w.r.t. the corner matrix.
double kappa2(const Mat3& A, Mat3* g) {
  const double det = A.determinant();
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  const Mat3 inv = A.inverse();
  const double fa = A.squaredNorm(), fi = inv.squaredNorm();
  if (g)
    *g =
        (2.0 / 9.0) * (fi * A - fa * (inv.transpose() * inv * inv.transpose()));
  return fa * fi / 9.0;
}

double energy(const Patch& pa, const Point& p, Point* grad) {
  const CornerTables& t = corner_tables();
  double e = 0;
  if (grad) grad->setZero();
  Mat3 g;
  for (const PatchCell& pc : pa.cells) {
    HexPoints x = pc.x;
    x[pc.a] = p;
    const int a = pc.a;
    e += kappa2(corner_matrix(x, a), grad ? &g : nullptr);
    if (!std::isfinite(e)) return e;
    if (grad)
      for (int k = 0; k < 3; ++k) *grad += ref::kCornerRst[a][k] * g.col(k);
    for (int k = 0; k < 3; ++k) {
      const int b = t.nbr[a][k];
      e += kappa2(corner_matrix(x, b), grad ? &g : nullptr);
      if (!std::isfinite(e)) return e;
      if (grad) *grad -= ref::kCornerRst[b][k] * g.col(k);
    }
  }
  return e;
}

// Scaled-Jacobian objective (to maximise): sum over the incident hexes of
// phi(S_h), S_h = soft-min over the hex's 8 corners of the corner scaled
// Jacobian det(A) / (|a0| |a1| |a2|), phi(S) = S - exp(-k (S - s0)) / k (a
// barrier below about s0; k = 0: phi(S) = S). Gradient analytic.
struct SjParams {
  double beta;        // soft-min sharpness
  double k;           // barrier steepness (0: none)
  double s0;          // barrier floor
  double floor = -2;  // no corner below this (-2: no such rule)
};

// Corner matrix of corner b of x with x[a] replaced by p.
Mat3 corner_matrix_at(const HexPoints& x, int a, const Point& p, int b) {
  const CornerTables& t = corner_tables();
  const Point& xb = b == a ? p : x[b];
  Mat3 A;
  for (int k = 0; k < 3; ++k) {
    const int n = t.nbr[b][k];
    A.col(k) = -ref::kCornerRst[b][k] * ((n == a ? p : x[n]) - xb);
  }
  return A;
}

// The 4 corners of pc that do not depend on its node, from the engine's
// cache when it has the cell (filled first when its entry is stale): the
// cached weights are computed exactly as here, so the sums are the same to
// the bit. Returns true when pc.cur came from the cache.
bool fixed_corners(Engine& e, PatchCell& pc, double beta) {
  const CornerTables& t = corner_tables();
  const int a = pc.a;
  const auto dep = [&](int b) {
    return b == a || b == t.nbr[a][0] || b == t.nbr[a][1] || b == t.nbr[a][2];
  };
  const auto weight = [&](int b) {
    return std::exp(-beta * sj_corner(corner_matrix(pc.x, b), nullptr));
  };
  pc.fixed_exp = 0;
  std::array<double, 8>* w = e.corner_weights(pc.c);
  if (!w) {
    for (int b = 0; b < 8; ++b)
      if (!dep(b)) pc.fixed_exp += weight(b);
    return false;
  }
  if (!e.corner_weights_ok(pc.c)) {
    for (int b = 0; b < 8; ++b) (*w)[b] = weight(b);
    e.set_corner_weights_ok(pc.c);
  }
  for (int b = 0; b < 8; ++b)
    if (!dep(b)) pc.fixed_exp += (*w)[b];
  pc.cur = {(*w)[a], (*w)[t.nbr[a][0]], (*w)[t.nbr[a][1]], (*w)[t.nbr[a][2]]};
  return true;
}

// After a kept move of the patch's node alone to exactly the point last
// evaluated: the dependent corners' weights are that evaluation's, so the
// engine's cache (cleared for these cells by the move) is exact again.
void keep_trial_weights(Engine& e, Patch& pa) {
  const CornerTables& t = corner_tables();
  for (PatchCell& pc : pa.cells) {
    std::array<double, 8>& w = *e.corner_weights(pc.c);
    const int a = pc.a;
    w[a] = pc.trial[0];
    for (int k = 0; k < 3; ++k) w[t.nbr[a][k]] = pc.trial[k + 1];
    pc.cur = pc.trial;
    e.set_corner_weights_ok(pc.c);
  }
}

// sj in [-1, 1] and beta <= ~300 keep exp(-beta sj) finite, so the soft-min
// S = -log(sum_c exp(-beta sj_c)) / beta needs no shift. -inf when a corner
// that depends on the node falls below sp.floor (the keep-the-worst rule).
// With a gradient, p is the node's position (its weights are pa's cur when
// known); without one, the weights go to each cell's trial.
double sj_objective(const Patch& pa, const Point& p, Point* grad,
                    const SjParams& sp) {
  const CornerTables& t = corner_tables();
  double f = 0;
  if (grad) grad->setZero();
  std::array<double, 4> w;
  std::array<Mat3, 4> g;
  for (const PatchCell& pc : pa.cells) {
    const int a = pc.a;
    const int cb[4] = {a, t.nbr[a][0], t.nbr[a][1], t.nbr[a][2]};
    double sum = pc.fixed_exp;
    for (int i = 0; i < 4; ++i) {
      const Mat3 A = corner_matrix_at(pc.x, a, p, cb[i]);
      if (i == 0 && (A.col(0).squaredNorm() < pa.min_len2 ||
                     A.col(1).squaredNorm() < pa.min_len2 ||
                     A.col(2).squaredNorm() < pa.min_len2))
        return -std::numeric_limits<double>::infinity();
      const double sj = sj_corner(A, grad ? &g[i] : nullptr);
      if (sj < sp.floor) return -std::numeric_limits<double>::infinity();
      if (grad && pa.weights_ok)
        w[i] = pc.cur[i];
      else
        w[i] = std::exp(-sp.beta * sj);
      if (!grad) pc.trial[i] = w[i];
      sum += w[i];
    }
    const double S = -std::log(sum) / sp.beta;
    const double ex = sp.k > 0 ? std::exp(-sp.k * (S - sp.s0)) : 0.0;
    f += S - (sp.k > 0 ? ex / sp.k : 0.0);
    if (grad) {
      const double dph = (1.0 + ex) / sum;
      for (int k = 0; k < 3; ++k)
        *grad += dph * w[0] * ref::kCornerRst[a][k] * g[0].col(k);
      for (int k = 0; k < 3; ++k) {
        const int b = cb[k + 1];
        *grad -= dph * w[k + 1] * ref::kCornerRst[b][k] * g[k + 1].col(k);
      }
    }
  }
  return f;
}

// Knupp-style untangling objective (to maximise, <= 0): the sum over the
// incident hexes of min(d_c - delta, 0), d_c the hex's smallest det J
// (centroid, Gauss points, corners), delta a small positive target. Unlike
// the smallest d_c alone, it is not blocked by a valid but poor neighbour.
double untangle_objective(const Patch& pa, const Point& p) {
  const double delta = 1e-3 * pa.len * pa.len * pa.len;
  double u = 0;
  for (const PatchCell& pc : pa.cells) {
    HexPoints x = pc.x;
    x[pc.a] = p;
    double d = min_detj_centroid_gauss(x);
    for (int b = 0; b < 8; ++b)
      d = std::min(d, corner_matrix(x, b).determinant() / 8);
    u += std::min(d - delta, 0.0);
  }
  return u;
}

void gather(const HexMesh& m, Engine& e, NodeId v, Patch& pa, double beta) {
  pa.cells.clear();
  pa.tangled = false;
  pa.weights_ok = beta > 0;
  // the shortest edge at v: the square root of the smallest squared length
  // (sqrt is monotonic and correctly rounded: the same value as the
  // smallest of the lengths, for one root instead of 3 per hex)
  double len2 = std::numeric_limits<double>::infinity();
  const CornerTables& t = corner_tables();
  const Point& p = m.point(v);
  for (CellId c : m.cells_of(v)) {
    if (!e.cell_ok(c)) pa.tangled = true;
    const auto& q = m.corners(c);
    int a = 0;
    while (a < 8 && q[a] != v) ++a;
    if (a == 8) continue;
    pa.cells.push_back({m.cell_points(c), a, c});
    const PatchCell& pc = pa.cells.back();
    if (beta > 0 && !fixed_corners(e, pa.cells.back(), beta))
      pa.weights_ok = false;
    for (int k = 0; k < 3; ++k)
      len2 = std::min(len2, (pc.x[t.nbr[a][k]] - p).squaredNorm());
  }
  pa.len = std::sqrt(len2);
}

void untangle_node(Engine& e, NodeId v, Patch& pa, Scratch& s, Counters& k) {
  const HexMesh& m = e.mesh();
  Point p = m.point(v);
  double u = untangle_objective(pa, p);
  const double h = 1e-3 * pa.len;
  for (int it = 0; it < 20; ++it) {
    Point g;
    for (int i = 0; i < 3; ++i) {
      Point a = p, b = p;
      a[i] += h;
      b[i] -= h;
      g[i] = (untangle_objective(pa, a) - untangle_objective(pa, b)) / (2 * h);
    }
    g = e.project_dir(v, g);
    if (!(g.norm() > 0)) break;
    g.normalize();
    double step = 0.5 * pa.len;
    bool better = false;
    for (int j = 0; j < 12; ++j, step *= 0.5) {
      const Point q =
          e.curved(v) ? e.project_point(v, p + step * g) : Point(p + step * g);
      const double uq = untangle_objective(pa, q);
      if (uq > u) {
        p = q;
        u = uq;
        better = true;
        break;
      }
    }
    if (!better || u >= 0) break;
  }
  if (p != m.point(v)) e.try_move(&v, &p, 1, s, k);
}

// `step` is the node's step length from the last sweep (0 = unknown): it
// grows after a success and shrinks after a failure, so most line searches
// end at their first trial.
// `ref_len` is the node's shortest edge before the smoothing: the scaled
// Jacobian does not see lengths, so without a bound a node could creep towards
// a neighbour step after step; no edge at the node may get shorter than
// kMinEdgeRatio times it (or than it is, if it already is). So no edge of the
// mesh ends shorter than kMinEdgeRatio times the shortest before.

template <class Obj>
void opt_node(Engine& e, NodeId v, int inner, Scratch& s, Counters& k,
              Patch& pa, float& step_memory, double ref_len, double beta,
              Obj&& obj) {
  const HexMesh& m = e.mesh();
  gather(m, e, v, pa, beta);
  if (pa.cells.empty() || !(pa.len > 0)) return;
  pa.min_len2 = std::min(pa.len, kMinEdgeRatio * ref_len);
  pa.min_len2 *= pa.min_len2;
  if (pa.tangled) {
    untangle_node(e, v, pa, s, k);
    gather(m, e, v, pa, beta);
  }
  for (int it = 0; it < inner; ++it) {
    const Point p = m.point(v);
    Point g;
    const double e0 = obj(pa, p, &g);
    if (!std::isfinite(e0)) return;
    g = e.project_dir(v, g);
    const double gn = g.norm();
    if (!(gn > 0)) return;
    const Point d = -g / gn;
    double step = step_memory > 0 ? std::min<double>(step_memory, 0.5 * pa.len)
                                  : 0.25 * pa.len;
    bool moved = false;
    for (int j = 0; j < 6; ++j, step *= 0.5) {
      // a curved node's trial is judged where the move will put it
      const Point q =
          e.curved(v) ? e.project_point(v, p + step * d) : Point(p + step * d);
      const double eq = obj(pa, q, nullptr);
      if (eq < e0 - 1e-4 * step * gn) {
        if (e.try_move(&v, &q, 1, s, k)) {
          moved = true;
          step_memory = static_cast<float>(2 * step);
          for (PatchCell& pc : pa.cells) pc.x[pc.a] = m.point(v);
          // snapped onto a plane, or hanging nodes followed: recompute
          if (pa.weights_ok && s.nodes.size() == 1 && m.point(v) == q)
            keep_trial_weights(e, pa);
          else
            pa.weights_ok = false;
        }
        break;
      }
    }
    if (!moved) {
      step_memory = static_cast<float>(0.25 * step);
      return;
    }
  }
}

// The smallest corner scaled Jacobian of a hex.
double cell_min_corner_sj(const HexMesh& m, CellId c) {
  const HexPoints x = m.cell_points(c);
  double mn = 1;
  for (int a = 0; a < 8; ++a)
    mn = std::min(mn, sj_corner(corner_matrix(x, a), nullptr));
  return mn;
}

// ---- opt's and cond's driver ------------------------------------------------
//
// The first full_sweeps sweeps visit every movable node; after them only the
// active set: the nodes of the hexes under active_below and of the hexes
// around a node that moved by more than active_move times its reference
// edge in the last sweep (a move changes its neighbours' objective, so the
// set grows back there). The sweeps stop when the active set's worst hex
// and its count of hexes under active_below stop improving.

// Per cell: the smallest corner scaled Jacobian (2 for a dead slot).
// Per-cell writes: the same for every thread count.
void cell_minima(const HexMesh& m, unsigned nt, std::vector<double>& q) {
  q.assign(m.num_cell_slots(), 2.0);
  parallel_blocks(q.size(), nt, 4096, [&](std::size_t lo, std::size_t hi) {
    for (std::size_t c = lo; c < hi; ++c)
      if (m.is_alive(CellId(c))) q[c] = cell_min_corner_sj(m, CellId(c));
  });
}

double min_of(const std::vector<double>& q) {
  double mn = 1;
  for (double v : q) mn = std::min(mn, v);
  return mn;
}

// The smallest corner_cap() of the mesh (1: nothing capped).
double surface_cap(const Engine& e, unsigned nt) {
  const HexMesh& m = e.mesh_view();
  std::vector<double> part(nt, 1.0);
  parallel_blocks(m.num_cell_slots(), nt, 4096,
                  [&](std::size_t b, std::size_t lo, std::size_t hi) {
                    for (std::size_t c = lo; c < hi; ++c)
                      if (m.is_alive(CellId(c)))
                        part[b] = std::min(part[b], corner_cap(e, CellId(c)));
                  });
  return *std::min_element(part.begin(), part.end());
}

struct OptRun {
  OptRun(Engine& en, const SmoothOptions& o, unsigned threads)
      : e(en), opt(o), nt(threads) {}
  Engine& e;
  const SmoothOptions& opt;
  unsigned nt;
  std::vector<Scratch> scratch;
  std::vector<Counters> counters;
  std::vector<Patch> patches;
  std::vector<double> ref_len;      // per node: shortest edge before
  std::vector<float> step_memory;   // per node
  std::vector<std::uint8_t> moved;  // per node: moved far in the last sweep
  std::vector<std::uint8_t> on;     // per node: in the active set
  std::vector<double> q;            // per cell: smallest corner sj
  SjParams sp{0, 0, 0};

  [[nodiscard]] std::size_t accepted() const {
    std::size_t a = 0;
    for (const Counters& c : counters) a += c.accepted;
    return a;
  }
};

// One sweep over `lists` (colour by colour), `inner` steps per node.
void opt_sweep(OptRun& r, const std::vector<std::vector<NodeId>>& lists,
               int inner) {
  const bool sj = r.opt.method == SmoothMethod::opt;
  const SjParams& sp = r.sp;
  const auto sj_obj = [&sp](const Patch& pa, const Point& p, Point* g) {
    const double f = -sj_objective(pa, p, g, sp);
    if (g) *g = -*g;
    return f;
  };
  const HexMesh& m = r.e.mesh();
  for_colours(lists, r.nt, r.scratch, r.counters,
              [&](NodeId v, Scratch& s, Counters& k) {
                // scratch index = thread block; patches follow the same index
                Patch& pa =
                    r.patches[static_cast<std::size_t>(&s - r.scratch.data())];
                const std::size_t i = v.idx();
                const Point p0 = m.point(v);
                k.work += m.cells_of(v).size();
                if (sj)
                  opt_node(r.e, v, inner, s, k, pa, r.step_memory[i],
                           r.ref_len[i], sp.beta, sj_obj);
                else
                  opt_node(r.e, v, inner, s, k, pa, r.step_memory[i],
                           r.ref_len[i], 0.0, energy);
                const double tol = r.opt.active_move * r.ref_len[i];
                r.moved[i] = (m.point(v) - p0).squaredNorm() > tol * tol;
              });
}

// The active set (r.on) and its lists per colour, in the colours' order:
// the movable corners of the hexes under `below` and of the hexes with a
// corner that moved far, and with `ring` their neighbours. Returns the set's
// size; worst and under get the smallest quality of its hexes and their count
// under `below`.
std::size_t active_lists(OptRun& r,
                         const std::vector<std::vector<NodeId>>& colours,
                         double below, bool ring,
                         std::vector<std::vector<NodeId>>& lists, double& worst,
                         std::size_t& under) {
  const HexMesh& m = r.e.mesh();
  std::fill(r.on.begin(), r.on.end(), std::uint8_t{0});
  worst = 1;
  under = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    const auto& cs = m.corners(CellId(c));
    bool hot = r.q[c] < below;
    under += hot ? 1 : 0;
    for (int a = 0; a < 8 && !hot; ++a) hot = r.moved[cs[a].idx()] != 0;
    if (!hot) continue;
    worst = std::min(worst, r.q[c]);
    for (NodeId u : cs) r.on[u.idx()] = 1;
  }
  // and their neighbours: the corners of every hex at a node of the set
  // (what holds a poor hex is often a node one ring out)
  for (std::size_t c = 0; ring && c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c))) continue;
    const auto& cs = m.corners(CellId(c));
    bool near = false;
    for (int a = 0; a < 8 && !near; ++a) near = r.on[cs[a].idx()] == 1;
    if (near)
      for (NodeId u : cs)
        if (!r.on[u.idx()]) r.on[u.idx()] = 2;
  }
  std::size_t n = 0;
  lists.resize(colours.size());
  for (std::size_t k = 0; k < colours.size(); ++k) {
    lists[k].clear();
    for (NodeId v : colours[k])
      if (r.on[v.idx()]) lists[k].push_back(v);
    n += lists[k].size();
  }
  return n;
}

std::size_t movable_count(const std::vector<std::vector<NodeId>>& colours) {
  std::size_t n = 0;
  for (const auto& c : colours) n += c.size();
  return n;
}

// The sweeps: full ones first, then the active set's.
void opt_sweeps(OptRun& r, const std::vector<std::vector<NodeId>>& colours,
                bool active, SmoothReport& rep) {
  const SmoothOptions& opt = r.opt;
  const bool sj = opt.method == SmoothMethod::opt;
  HexMesh& m = r.e.mesh();
  std::vector<std::vector<NodeId>> lists;
  double prev_worst = -2;
  std::size_t prev_under = std::numeric_limits<std::size_t>::max();
  // Progress prints at multiples of 4096 ticks: one sweep is 4096
  const std::size_t unit = 4096;
  Progress progress("smoothing sweeps",
                    static_cast<std::size_t>(opt.iterations) * unit);
  for (int it = 0; it < opt.iterations; ++it) {
    progress.tick(static_cast<std::size_t>(it) * unit);
    const std::size_t before = r.accepted();
    cell_minima(m, r.nt, r.q);
    // the worst corner of the mesh never gets worse: no step may take a
    // corner below the sweep's starting minimum
    r.sp.floor = sj && opt.sj_keep_worst ? min_of(r.q) : -2.0;
    r.e.set_dependent_floor(r.sp.floor);
    const int fs = opt.full_sweeps;
    const double ab = opt.active_below;
    const bool full = !active || it < fs;
    std::size_t n = movable_count(colours);
    if (!full) {
      double worst = 1;
      std::size_t under = 0;
      // the neighbours' ring made the set on the joint 99 % of the nodes
      n = active_lists(r, colours, ab, false, lists, worst, under);
      if (n == 0) break;
      if (it > fs && !(worst > prev_worst) && under >= prev_under)
        break;  // the active set stopped improving
      prev_worst = worst;
      prev_under = under;
    }
    opt_sweep(r, full ? colours : lists, opt.inner_steps);
    ++rep.sweeps;
    rep.sweep_visits += n;
    if (r.accepted() == before) break;
  }
}

// opt's polish: the nodes of the hexes still under the barrier's floor, 4
// steps each, colour by colour as the sweeps (so the same for every thread
// count); it stops when a pass stops gaining (the worst of those hexes
// rose by under 1e-5 and their count fell by under 1 %) or accepts nothing.
void polish_passes(OptRun& r, const std::vector<std::vector<NodeId>>& colours,
                   SmoothReport& rep) {
  const SmoothOptions& opt = r.opt;
  std::vector<std::vector<NodeId>> lists;
  double prev_worst = -2;
  std::size_t prev_under = std::numeric_limits<std::size_t>::max();
  std::fill(r.moved.begin(), r.moved.end(), std::uint8_t{0});
  for (int it = 0; it < opt.polish_sweeps; ++it) {
    cell_minima(r.e.mesh(), r.nt, r.q);
    r.sp.floor = opt.sj_keep_worst ? min_of(r.q) : -2.0;
    r.e.set_dependent_floor(r.sp.floor);
    double worst = 1;
    std::size_t under = 0;
    const std::size_t n =
        active_lists(r, colours, opt.sj_floor, false, lists, worst, under);
    if (n == 0) break;
    // gaining: the worst rose, or the count under the floor fell by 1 %
    if (it > 0 && !(worst > prev_worst + 1e-5) &&
        100 * (prev_under - std::min(prev_under, under)) < prev_under)
      break;
    prev_worst = worst;
    prev_under = under;
    const std::size_t before = r.accepted();
    opt_sweep(r, lists, 4);
    std::fill(r.moved.begin(), r.moved.end(), std::uint8_t{0});
    ++rep.polish_sweeps;
    rep.polish_nodes += n;
    if (r.accepted() == before) break;
  }
}

// The thesis's smoothers and iso: every sweep over every node.
void thesis_sweeps(OptRun& o, const std::vector<std::vector<NodeId>>& colours,
                   SmoothReport& r) {
  const SmoothOptions& opt = o.opt;
  Engine& e = o.e;
  std::vector<Scratch>& scratch = o.scratch;
  std::vector<Counters>& counters = o.counters;
  for (int it = 0; it < opt.iterations; ++it) {
    const std::size_t before = o.accepted();
    switch (opt.method) {
      case SmoothMethod::iso:
        iso_sweep(e, colours, opt.weight, scratch, counters);
        break;
      case SmoothMethod::skew:
        skew_rotate_sweep(e, scratch[0], counters[0]);
        break;
      case SmoothMethod::ar:
        ar_fix_sweep(e, scratch[0], counters[0]);
        break;
      case SmoothMethod::thesis:
        skew_rotate_sweep(e, scratch[0], counters[0]);
        ar_fix_sweep(e, scratch[0], counters[0]);
        iso_sweep(e, colours, opt.weight, scratch, counters);
        break;
      default:
        return;
    }
    ++r.sweeps;
    if (o.accepted() == before) break;
  }
}

// The joint polish, its budget the work of the sweeps and polish passes.
void run_joint_polish(OptRun& o, SmoothReport& r) {
  const auto j0 = std::chrono::steady_clock::now();
  // never more work than the sweeps and polish passes before it
  std::size_t sweep_work = 0;
  for (const Counters& c : o.counters) sweep_work += c.work;
  const JointStats js =
      joint_polish(o.e, o.opt.joint_target, o.opt.joint_patches, sweep_work,
                   o.ref_len, o.scratch[0], o.counters[0]);
  r.sweep_work = sweep_work;
  r.joint_patches = js.patches;
  r.joint_improved = js.improved;
  r.joint_locked = js.locked;
  r.joint_capped = js.capped;
  r.joint_bad = js.bad;
  r.joint_work = js.work;
  r.joint_budget_hit = js.budget_hit;
  r.joint_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - j0)
          .count();
}

// The smoothing itself, between the two quality reports: the engine and the
// optimiser's arrays (about 150 bytes per hex) are freed when it returns,
// before the report after smoothing allocates its own.
void run_smoother(HexMesh& m, const SmoothOptions& opt, SmoothReport& r) {
  const auto t0 = std::chrono::steady_clock::now();
  Engine e(m, opt);
  const auto colours = e.colour();
  r.interior_nodes = e.count(Kind::interior);
  r.plane_nodes = e.count(Kind::plane);
  r.line_nodes = e.count(Kind::line);
  r.hanging_nodes = e.count(Kind::hanging);
  r.surface_nodes = e.count(Kind::surface);
  r.curve_nodes = e.count(Kind::curve);
  r.fixed_nodes = m.num_nodes() - r.interior_nodes - r.plane_nodes -
                  r.line_nodes - r.hanging_nodes - r.surface_nodes -
                  r.curve_nodes;
  r.colours = colours.size();
  r.surface_cap = surface_cap(e, resolve_threads(opt.threads));
  const auto t1 = std::chrono::steady_clock::now();
  r.classify_seconds = std::chrono::duration<double>(t1 - t0).count();

  const unsigned nt = resolve_threads(opt.threads);
  const bool optimiser =
      opt.method == SmoothMethod::opt || opt.method == SmoothMethod::cond;
  OptRun o(e, opt, nt);
  o.scratch.resize(nt);
  o.counters.resize(nt);
  o.patches.resize(nt);
  o.sp = {opt.sj_sharpness, opt.sj_barrier, opt.sj_floor};
  if (opt.method == SmoothMethod::opt && o.sp.beta > 0)
    e.enable_corner_weights();
  if (optimiser) {
    o.ref_len.assign(m.num_node_slots(), 0.0);
    o.step_memory.assign(m.num_node_slots(), 0.0f);
    o.moved.assign(m.num_node_slots(), 0);
    o.on.assign(m.num_node_slots(), 0);
    // every movable node's shortest edge before any node moves: the edge
    // rule's reference (set at a node's first visit instead, it could
    // start from an edge that a neighbour has already shortened)
    for (std::size_t v = 0; v < o.ref_len.size(); ++v)
      if (e.movable(NodeId(v))) o.ref_len[v] = shortest_edge_at(m, NodeId(v));
    // hanging nodes move with their parents, outside any node's active
    // hexes: graded meshes keep the full sweeps
    opt_sweeps(o, colours, opt.active_set && r.hanging_nodes == 0, r);
  } else
    thesis_sweeps(o, colours, r);
  const auto ti = std::chrono::steady_clock::now();
  r.iterate_seconds = std::chrono::duration<double>(ti - t1).count();
  if (opt.method == SmoothMethod::opt && opt.iterations > 0) {
    polish_passes(o, colours, r);
    r.polish_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - ti)
            .count();
    e.set_dependent_floor(-2.0);  // the joint polish moves no parent
    if (opt.joint_patches > 0) run_joint_polish(o, r);
  }
  Counters total;
  for (const auto& c : o.counters) total.add(c);
  r.moves_tried = total.tried;
  r.accepted = total.accepted;
  r.reverted = total.reverted;
  r.boundary_rejected = total.boundary_rejected;
  const auto t2 = std::chrono::steady_clock::now();
  r.sweep_seconds = std::chrono::duration<double>(t2 - t1).count();
  r.seconds = std::chrono::duration<double>(t2 - t0).count();
}

}  // namespace

SmoothReport smooth(HexMesh& m, const SmoothOptions& opt) {
  if (opt.iterations < 0) throw InvalidInput("smooth: iterations must be >= 0");
  if (!(opt.weight >= 0 && opt.weight <= 1))
    throw InvalidInput("smooth: weight must be in [0, 1]");
  if (!(opt.joint_target > -1 && opt.joint_target <= 1))
    throw InvalidInput("smooth: joint_target must be in (-1, 1]");
  if (!(opt.curved_slide_angle >= 0 && opt.curved_slide_angle < 90))
    throw InvalidInput("smooth: curved_slide_angle must be in [0, 90)");
  if (!(opt.curved_slide_deviation > 0 &&
        std::isfinite(opt.curved_slide_deviation)))
    throw InvalidInput("smooth: curved_slide_deviation must be > 0");
  if (!m.has_adjacency()) m.build_adjacency();
  SmoothReport r;
  r.method = opt.method;
  r.before = smooth_quality(m, opt.threads);
  run_smoother(m, opt, r);
  r.after = smooth_quality(m, opt.threads);
  r.volume_change = r.after.volume - r.before.volume;
  r.volume_change_rel =
      r.before.volume != 0 ? r.volume_change / r.before.volume : 0;
  return r;
}

struct LocalSmoother::Impl {
  Impl(HexMesh& m, const SmoothOptions& o)
      : opt(o), e(m, opt, Engine::Local{}) {}
  SmoothOptions opt;  // before e, which keeps a reference to it
  Engine e;
  Scratch scratch;
  Counters counters;
  Patch patch;
  std::vector<NodeId> movable;
  std::vector<float> step;
  std::vector<double> ref_len;
};

LocalSmoother::LocalSmoother(HexMesh& m, const SmoothOptions& opt) {
  if (!m.has_adjacency()) m.build_adjacency();
  impl_ = std::make_unique<Impl>(m, opt);
}

LocalSmoother::~LocalSmoother() = default;

LocalSmoother::Result LocalSmoother::smooth(const std::vector<NodeId>& nodes) {
  Impl& d = *impl_;
  Result r;
  d.e.localize(nodes, d.movable, r.cells);
  r.movable = d.movable.size();
  if (d.movable.empty()) return r;
  const HexMesh& m = d.e.mesh_view();
  // the worst corner around never gets worse (as opt's sweeps, locally)
  double worst = 1;
  for (CellId c : r.cells) worst = std::min(worst, cell_min_corner_sj(m, c));
  const SmoothOptions& opt = d.opt;
  const SjParams sp{opt.sj_sharpness, opt.sj_barrier, opt.sj_floor,
                    opt.sj_keep_worst ? worst : -2.0};
  d.e.set_dependent_floor(sp.floor);
  const auto obj = [&sp](const Patch& pa, const Point& p, Point* g) {
    const double f = -sj_objective(pa, p, g, sp);
    if (g) *g = -*g;
    return f;
  };
  const std::size_t n = d.movable.size();
  d.step.assign(n, 0.0f);
  d.ref_len.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    d.ref_len[i] = shortest_edge_at(m, d.movable[i]);
  const std::size_t start = d.counters.accepted;
  for (int it = 0; it < opt.iterations; ++it) {
    const std::size_t before = d.counters.accepted;
    for (std::size_t i = 0; i < n; ++i)
      opt_node(d.e, d.movable[i], opt.inner_steps, d.scratch, d.counters,
               d.patch, d.step[i], d.ref_len[i], sp.beta, obj);
    ++r.sweeps;
    if (d.counters.accepted == before) break;
  }
  r.accepted = d.counters.accepted - start;
  return r;
}

std::string format_smooth_report(const SmoothReport& r) {
  char b[2048];
  auto line = [](const char* what, const SmoothQuality& q) {
    char l[400];
    std::snprintf(l, sizeof l,
                  "  %-7s scaled Jacobian min %.4f mean %.4f, < 0.2: %zu, "
                  "DP <= 0: %zu (%.3f %%), outside thesis tolerances: %.2f %%, "
                  "inverted: %zu\n",
                  what, q.min_scaled_jacobian, q.mean_scaled_jacobian,
                  q.scaled_jacobian_below_0_2, q.dp_nonpositive,
                  q.dp_nonpositive_pct, q.outside_tolerance_pct, q.inverted);
    return std::string(l);
  };
  std::snprintf(b, sizeof b,
                "smooth (%s): %d sweeps + %d polish passes (%zu node visits), "
                "joint polish %zu hexes (%zu raised, %zu locked, %zu capped, "
                "%.2f s), "
                "%zu moves accepted, %zu reverted "
                "(would invert), %zu not exactly on the boundary; %.3f s "
                "(classify %.3f s, sweeps %.3f s)\n"
                "  nodes: %zu interior, %zu sliding in planes, %zu on edges, "
                "%zu on curved patches, %zu on curved creases, %zu fixed, %zu "
                "hanging; %zu colours\n"
                "  volume change %.3g (relative %.3g)\n",
                std::string(to_string(r.method)).c_str(), r.sweeps,
                r.polish_sweeps, r.polish_nodes, r.joint_patches,
                r.joint_improved, r.joint_locked, r.joint_capped,
                r.joint_seconds, r.accepted, r.reverted, r.boundary_rejected,
                r.seconds, r.classify_seconds, r.sweep_seconds,
                r.interior_nodes, r.plane_nodes, r.line_nodes, r.surface_nodes,
                r.curve_nodes, r.fixed_nodes, r.hanging_nodes, r.colours,
                r.volume_change, r.volume_change_rel);
  return std::string(b) + line("before", r.before) + line("after", r.after);
}

}  // namespace tthex
