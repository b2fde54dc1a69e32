// tthex -- opt's joint polish: the movable corners of one poor hex move
// together to raise the smallest scaled-Jacobian term (corner or centre)
// that depends on them. Node-by-node ascent stops where the worst corner is
// held by two hexes that only a joint move of several nodes can lift
// together. docs/smoothing.md, "The joint polish".
#include "core/progress.h"
#include "core/reference_hex.h"
#include "hexmesh/smooth/smooth_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace tthex::smooth_detail {

namespace {

constexpr double kEps0 = 0.02, kEpsMin = 1e-4;  // the active set's width
constexpr int kSteps = 40;                      // ascent steps per patch
constexpr double kNear = 0.05;         // "near the worst" for the wider patch
constexpr double kLengthMargin = 1.2;  // an edge this close to its floor
constexpr double kAtCap = 1e-3;        // a hex this close to its surface cap

// A hex and which of its 8 corners depend on the patch's nodes.
struct JCell {
  CellId c;
  std::array<int, 8> node;  // patch index of corner i, or -1
  std::uint8_t dep = 0;     // bit b: corner b's matrix uses a patch node
};

struct Joint {
  std::vector<NodeId> nodes;
  std::vector<JCell> cells;
};

// The smallest of a hex's corner and centre terms.
double cell_corner_min(const HexMesh& m, CellId c) {
  const HexPoints x = m.cell_points(c);
  double mn = sj_corner(centre_matrix(x), nullptr);
  for (int a = 0; a < 8; ++a)
    mn = std::min(mn, sj_corner(corner_matrix(x, a), nullptr));
  return mn;
}

// The patch of hexes `seed`: their movable corners (without hanging nodes
// that follow them) and every hex around those.
bool build(const HexMesh& m, const Engine& e, const std::vector<CellId>& seed,
           Joint& j) {
  j.nodes.clear();
  j.cells.clear();
  for (CellId c : seed)
    for (NodeId u : m.corners(c))
      if (e.movable(u) && !e.has_dependents(u) &&
          std::find(j.nodes.begin(), j.nodes.end(), u) == j.nodes.end())
        j.nodes.push_back(u);
  if (j.nodes.empty()) return false;
  std::vector<CellId> cells;
  for (NodeId u : j.nodes)
    for (CellId d : m.cells_of(u)) cells.push_back(d);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  const CornerTables& t = corner_tables();
  for (CellId d : cells) {
    JCell jc{d, {}, 0};
    const auto& q = m.corners(d);
    for (int a = 0; a < 8; ++a) {
      const auto it = std::find(j.nodes.begin(), j.nodes.end(), q[a]);
      jc.node[a] =
          it == j.nodes.end() ? -1 : static_cast<int>(it - j.nodes.begin());
    }
    for (int b = 0; b < 8; ++b) {
      bool uses = jc.node[b] >= 0;
      for (int k = 0; k < 3; ++k) uses = uses || jc.node[t.nbr[b][k]] >= 0;
      if (uses) jc.dep |= static_cast<std::uint8_t>(1u << b);
    }
    j.cells.push_back(jc);
  }
  return true;
}

// The smallest dependent scaled Jacobian term: the corners that depend on
// the patch, and the centre (principal axes) of every patch hex, as in
// Verdict's hex scaled Jacobian. Without the centre, raising the corners
// can flatten a hex's middle.
double evaluate(const HexMesh& m, const Joint& j, Counters& k) {
  k.work += j.cells.size();
  double mn = std::numeric_limits<double>::infinity();
  for (const JCell& jc : j.cells) {
    const HexPoints x = m.cell_points(jc.c);
    mn = std::min(mn, sj_corner(centre_matrix(x), nullptr));
    for (int b = 0; b < 8; ++b)
      if (jc.dep >> b & 1)
        mn = std::min(mn, sj_corner(corner_matrix(x, b), nullptr));
  }
  return mn;
}

// The gradients (w.r.t. the patch nodes, projected onto their freedom;
// 3 per node) of the dependent terms within eps of the smallest `mn`.
void active_gradients(const HexMesh& m, const Engine& e, const Joint& j,
                      double mn, double eps, Counters& wk,
                      std::vector<std::vector<double>>& out) {
  wk.work += j.cells.size();
  const CornerTables& t = corner_tables();
  const std::size_t n = j.nodes.size();
  out.clear();
  Mat3 g;
  std::vector<Point> gp(n);
  const auto push = [&] {
    std::vector<double> flat(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const Point q = e.project_dir(j.nodes[i], gp[i]);
      for (int k = 0; k < 3; ++k)
        flat[3 * i + static_cast<std::size_t>(k)] = q[k];
    }
    out.push_back(std::move(flat));
  };
  for (const JCell& jc : j.cells) {
    const HexPoints x = m.cell_points(jc.c);
    if (sj_corner(centre_matrix(x), &g) < mn + eps) {
      for (Point& p : gp) p.setZero();
      for (int b = 0; b < 8; ++b)
        if (jc.node[b] >= 0)
          for (int k = 0; k < 3; ++k)
            gp[static_cast<std::size_t>(jc.node[b])] +=
                ref::kCornerRst[b][k] * g.col(k);
      push();
    }
    for (int b = 0; b < 8; ++b) {
      if (!(jc.dep >> b & 1)) continue;
      if (!(sj_corner(corner_matrix(x, b), &g) < mn + eps)) continue;
      for (Point& p : gp) p.setZero();
      if (jc.node[b] >= 0)
        for (int k = 0; k < 3; ++k)
          gp[static_cast<std::size_t>(jc.node[b])] +=
              ref::kCornerRst[b][k] * g.col(k);
      for (int k = 0; k < 3; ++k) {
        const int v = jc.node[t.nbr[b][k]];
        if (v >= 0)
          gp[static_cast<std::size_t>(v)] -= ref::kCornerRst[b][k] * g.col(k);
      }
      push();
    }
  }
}

// The edges at the patch nodes that are close to their shortest allowed
// length (floor_len) become constraints of the direction search: the
// gradient of their length (times scale, to compare with the corners')
// joins the set, so the direction does not shorten them.
void length_gradients(const HexMesh& m, const Engine& e, const Joint& j,
                      const std::vector<double>& floor_len, double scale,
                      std::vector<std::vector<double>>& out) {
  const CornerTables& t = corner_tables();
  const std::size_t n = j.nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    const NodeId v = j.nodes[i];
    for (CellId c : m.cells_of(v)) {
      const auto& q = m.corners(c);
      int a = 0;
      while (a < 8 && q[a] != v) ++a;
      if (a == 8) continue;
      for (int kk = 0; kk < 3; ++kk) {
        const NodeId u = q[t.nbr[a][kk]];
        const Point d = m.point(v) - m.point(u);
        const double l = d.norm();
        if (!(l < kLengthMargin * floor_len[i]) || !(l > 0)) continue;
        std::vector<double> flat(3 * n, 0.0);
        const Point gv = e.project_dir(v, d * (scale / l));
        for (int x = 0; x < 3; ++x)
          flat[3 * i + static_cast<std::size_t>(x)] = gv[x];
        const auto it = std::find(j.nodes.begin(), j.nodes.end(), u);
        if (it != j.nodes.end()) {
          const std::size_t p = static_cast<std::size_t>(it - j.nodes.begin());
          const Point gu = e.project_dir(u, -d * (scale / l));
          for (int x = 0; x < 3; ++x)
            flat[3 * p + static_cast<std::size_t>(x)] = gu[x];
        }
        out.push_back(std::move(flat));
      }
    }
  }
}

// The point of least norm in the convex hull of g (Frank-Wolfe with exact
// line search; Gilbert's algorithm): the steepest ascent direction of the
// smallest of the linearised corners. Every g_i . d >= |d|^2 at the optimum,
// so a short step along d raises every active corner.
// A gradient moves at most the 8 nodes of one hex, out of the patch's n:
// the iteration runs on the Gram matrix of the gradients' nonzeros and on
// x's convex weights, so that an iteration costs O(g.size()), not
// O(g.size() n) (the joint's Mesh_3 hexes: patches of hundreds of nodes took
// 93 s in 140 patches). Returns the work done, in Gram entries.
std::size_t min_norm_point(const std::vector<std::vector<double>>& g,
                           std::vector<double>& x) {
  const std::size_t m = g.size(), dim = g[0].size();
  std::vector<std::vector<std::pair<std::size_t, double>>> nz(m);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t k = 0; k < dim; ++k)
      if (g[i][k] != 0) nz[i].emplace_back(k, g[i][k]);
  std::vector<double> gram(m * m, 0.0), dense(dim, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    for (const auto& [k, v] : nz[i]) dense[k] = v;
    for (std::size_t l = i; l < m; ++l) {
      double d = 0;
      for (const auto& [k, v] : nz[l]) d += dense[k] * v;
      gram[i * m + l] = gram[l * m + i] = d;
    }
    for (const auto& [k, v] : nz[i]) dense[k] = 0;
  }
  // x = sum w_i g_i; xg_i = x . g_i
  std::vector<double> w(m, 0.0), xg(gram.begin(), gram.begin() + m);
  w[0] = 1;
  double xx = gram[0];
  std::size_t work = m * m;
  for (int it = 0; it < 500; ++it, work += m) {
    const std::size_t best = static_cast<std::size_t>(
        std::min_element(xg.begin(), xg.end()) - xg.begin());
    const double bd = xg[best];
    if (xx - bd <= 1e-12 * xx) break;  // x . g_i >= |x|^2 for every i
    const double den = xx - 2 * bd + gram[best * m + best];  // |x - g_b|^2
    if (!(den > 0)) break;
    const double tt = std::clamp((xx - bd) / den, 0.0, 1.0);
    for (std::size_t i = 0; i < m; ++i) {
      w[i] *= 1 - tt;
      xg[i] = (1 - tt) * xg[i] + tt * gram[best * m + i];
    }
    w[best] += tt;
    xx = (1 - tt) * (1 - tt) * xx + 2 * tt * (1 - tt) * bd +
         tt * tt * gram[best * m + best];
  }
  x.assign(dim, 0.0);
  for (std::size_t i = 0; i < m; ++i)
    for (const auto& [k, v] : nz[i]) x[k] += w[i] * v;
  return work;
}

// Ascends the patch's smallest dependent corner by epsilon-steepest ascent:
// the direction is the least-norm convex combination of the gradients of
// the corners within eps of the smallest; eps shrinks when no step along it
// helps. True when the smallest rose.
bool optimise(Engine& e, Joint& j, const std::vector<double>& ref_len,
              Scratch& s, Counters& k, std::size_t work_end) {
  HexMesh& m = e.mesh();
  const std::size_t n = j.nodes.size();
  std::vector<double> floor_len(n);
  double len = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double l = shortest_edge_at(m, j.nodes[i]);
    floor_len[i] = std::min(l, kMinEdgeRatio * ref_len[j.nodes[i].idx()]);
    len = std::min(len, l);
  }
  if (!(len > 0) || !std::isfinite(len)) return false;
  const double start = evaluate(m, j, k);
  double f = start, eps = kEps0, step = 0.05 * len;
  std::vector<Point> old(n), target(n);
  std::vector<std::vector<double>> grads;
  std::vector<double> d;
  // work_end: the polish's budget ends inside a patch too
  for (int it = 0; it < kSteps && eps >= kEpsMin && k.work < work_end;) {
    active_gradients(m, e, j, f, eps, k, grads);
    if (grads.empty()) break;
    length_gradients(m, e, j, floor_len, 1.0 / len, grads);
    // a unit of work, a hex's terms, takes the time of about 256 Gram
    // entries (measured: the joint's polish then runs as long per unit as
    // the sweeps)
    k.work += min_norm_point(grads, d) / 256;
    double dmax = 0;
    for (std::size_t i = 0; i < n; ++i)
      dmax = std::max(dmax, Point(d[3 * i], d[3 * i + 1], d[3 * i + 2]).norm());
    if (!(dmax > 1e-9)) {  // stationary for this eps
      eps *= 0.25;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) old[i] = m.point(j.nodes[i]);
    bool moved = false;
    double tstep = step;
    for (int tr = 0; tr < 10 && !moved; ++tr, tstep *= 0.5) {
      for (std::size_t i = 0; i < n; ++i)
        target[i] = e.project_point(
            j.nodes[i], old[i] + (tstep / dmax) * Point(d[3 * i], d[3 * i + 1],
                                                        d[3 * i + 2]));
      // judge the trial positions in place, then restore
      for (std::size_t i = 0; i < n; ++i) m.set_point(j.nodes[i], target[i]);
      bool lengths_ok = true;
      for (std::size_t i = 0; i < n && lengths_ok; ++i)
        lengths_ok = shortest_edge_at(m, j.nodes[i]) >= floor_len[i];
      const double ft = lengths_ok ? evaluate(m, j, k) : -2.0;
      for (std::size_t i = 0; i < n; ++i) m.set_point(j.nodes[i], old[i]);
      if (!(ft > f)) continue;
      if (!e.try_move(j.nodes.data(), target.data(), static_cast<int>(n), s, k))
        continue;
      // the snap onto a plane / line moves a node by a few ulps
      const double fa = evaluate(m, j, k);
      if (fa > f) {
        f = fa;
        moved = true;
        step = std::min(2 * tstep, 0.5 * len);
      } else {
        e.try_move(j.nodes.data(), old.data(), static_cast<int>(n), s, k);
      }
    }
    if (moved) {
      ++it;
    } else {
      eps *= 0.25;
    }
  }
  return f > start;
}

// True when the hex's worst term is a corner whose node and three edge
// neighbours can none of them move: no patch can lift it (the femur's
// boundary-locked hexes).
bool locked(const HexMesh& m, const Engine& e, CellId c) {
  const HexPoints x = m.cell_points(c);
  const auto& q = m.corners(c);
  const CornerTables& t = corner_tables();
  int worst = -1;  // -1: the centre
  double mn = sj_corner(centre_matrix(x), nullptr);
  for (int a = 0; a < 8; ++a) {
    const double v = sj_corner(corner_matrix(x, a), nullptr);
    if (v < mn) {
      mn = v;
      worst = a;
    }
  }
  const auto free = [&](NodeId u) {
    return e.movable(u) && !e.has_dependents(u);
  };
  if (worst < 0) {
    for (NodeId u : q)
      if (free(u)) return false;
    return true;
  }
  if (free(q[worst])) return false;
  for (int k = 0; k < 3; ++k)
    if (free(q[t.nbr[worst][k]])) return false;
  return true;
}

}  // namespace

double corner_cap(const Engine& e, CellId c) {
  const HexMesh& m = e.mesh_view();
  const HexPoints x = m.cell_points(c);
  const auto& q = m.corners(c);
  const CornerTables& t = corner_tables();
  double cap = 1;
  for (int a = 0; a < 8; ++a) {
    if (e.kind(q[a]) != Kind::fixed) continue;
    const Mat3 A = corner_matrix(x, a);
    int fixed[3], nf = 0;
    for (int k = 0; k < 3; ++k)
      if (e.direction_fixed(q[a], q[t.nbr[a][k]])) fixed[nf++] = k;
    if (nf == 3) {
      cap = std::min(cap, sj_corner(A, nullptr));
    } else if (nf == 2) {
      const Point u = A.col(fixed[0]).normalized(),
                  w = A.col(fixed[1]).normalized();
      cap = std::min(cap, u.cross(w).norm());
    }
  }
  return cap;
}

JointStats joint_polish(Engine& e, double target, std::size_t max_patches,
                        std::size_t max_work,
                        const std::vector<double>& ref_len, Scratch& s,
                        Counters& k) {
  HexMesh& m = e.mesh();
  JointStats st;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  std::vector<double> q(m.num_cell_slots(), 2.0);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    if (!m.is_alive(CellId(c)) || !e.cell_ok(CellId(c))) continue;
    q[c] = cell_corner_min(m, CellId(c));
    if (q[c] < target) heap.emplace(q[c], static_cast<std::uint32_t>(c));
  }
  st.bad = heap.size();
  // the budget: a few patches per poor hex, and no more work than asked
  max_patches = std::min(max_patches, kPatchesPerBad * st.bad);
  const std::size_t work0 = k.work;
  Progress progress("joint polish", max_work);
  Joint j;
  std::vector<CellId> seed;
  std::vector<std::uint8_t> capped(m.num_cell_slots(), 0);
  while (!heap.empty()) {
    st.work = k.work - work0;
    if (st.patches >= max_patches || st.work >= max_work) {
      st.budget_hit = true;
      break;
    }
    progress.tick(st.work & ~std::size_t{0xfff});
    const auto [qv, ci] = heap.top();
    heap.pop();
    if (qv != q[ci] || capped[ci]) continue;  // stale, or known capped
    if (locked(m, e, CellId(ci))) {
      ++st.locked;
      continue;
    }
    // the fixed boundary holds it at its cap, under the target: no patch
    // can lift it (one under its cap still may, up to the cap)
    if (const double cap = corner_cap(e, CellId(ci));
        cap < target && qv >= cap - kAtCap) {
      capped[ci] = 1;
      ++st.capped;
      continue;
    }
    seed.assign(1, CellId(ci));
    if (!build(m, e, seed, j)) continue;
    ++st.patches;
    bool up = optimise(e, j, ref_len, s, k, work0 + max_work);
    if (!up) {
      // held by the hexes around: let the nodes of the hexes whose
      // dependent corners are near the patch's worst move too
      const double f = evaluate(m, j, k);
      for (const JCell& jc : j.cells) {
        const HexPoints x = m.cell_points(jc.c);
        for (int b = 0; b < 8; ++b)
          if ((jc.dep >> b & 1) &&
              sj_corner(corner_matrix(x, b), nullptr) < f + kNear) {
            if (jc.c != CellId(ci)) seed.push_back(jc.c);
            break;
          }
      }
      if (seed.size() > 1 && build(m, e, seed, j))
        up = optimise(e, j, ref_len, s, k, work0 + max_work);
    }
    if (!up) continue;
    ++st.improved;
    for (const JCell& jc : j.cells) {
      const std::size_t c = jc.c.idx();
      q[c] = cell_corner_min(m, jc.c);
      if (q[c] < target) heap.emplace(q[c], static_cast<std::uint32_t>(c));
    }
  }
  st.work = k.work - work0;
  return st;
}

}  // namespace tthex::smooth_detail
