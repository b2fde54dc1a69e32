#include "hexmesh/element/transition.h"

#include "core/error.h"
#include "core/hex_jacobian.h"

#include <algorithm>
#include <string>

namespace tthex {

namespace {

// 1-D factor f(s, c): hat at c = 0, linear L-/L+ at c = -1/+1.
double factor(double s, int c) {
  if (c == 0) return 1.0 - std::abs(s);
  return c < 0 ? 0.5 * (1 - s) : 0.5 * (1 + s);
}

double base(const std::array<int, 3>& c, double r, double s, double t) {
  return factor(r, c[0]) * factor(s, c[1]) * factor(t, c[2]);
}

// base() of every slot at every lattice point, as a table: the lattice's
// parameters are -1, 0, 1, so every factor and product is exact (0, 1/8,
// 1/4, 1/2, 1) and the same as computed at run time.
constexpr double factor_c(double s, int c) {
  if (c == 0) return 1.0 - (s < 0 ? -s : s);
  return c < 0 ? 0.5 * (1 - s) : 0.5 * (1 + s);
}
struct LatticeWeights {
  std::array<std::array<double, 26>, 27> w{};
  // the slots of non-zero weight, in slot order, per lattice point
  std::array<std::array<int, 26>, 27> nz{};
  std::array<int, 27> n_nz{};
};
constexpr LatticeWeights make_lattice_weights() {
  LatticeWeights t;
  for (int l = 0; l < 27; ++l) {
    const double r = l % 3 - 1.0, s = (l / 3) % 3 - 1.0, u = l / 9 - 1.0;
    for (int q = 0; q < 26; ++q) {
      const auto c = ref::slot_rst(q);
      const double w =
          factor_c(r, c[0]) * factor_c(s, c[1]) * factor_c(u, c[2]);
      t.w[l][q] = w;
      if (w != 0) t.nz[l][t.n_nz[l]++] = q;
    }
  }
  return t;
}
constexpr LatticeWeights kLattice = make_lattice_weights();
static_assert(lattice_index(2, 1, 0) == 5);  // l = (k * 3 + j) * 3 + i

}  // namespace

std::array<Point, 27> transition_lattice(const HexMesh& m, CellId c) {
  std::array<Point, 27> out;
  std::array<Point, 26> x;
  std::array<bool, 26> present{};
  for (int s = 0; s < 26; ++s) {
    const NodeId v = m.slot(c, s);
    present[s] = v.is_valid();
    if (present[s]) x[s] = m.point(v);
  }
  // surpluses
  std::array<Point, 12> de;
  for (int e = 0; e < 12; ++e)
    de[e] = present[8 + e] ? Point(x[8 + e] - 0.5 * (x[ref::kEdge[e][0]] +
                                                     x[ref::kEdge[e][1]]))
                           : Point(Point::Zero());
  std::array<Point, 6> df;
  for (int f = 0; f < 6; ++f) {
    df[f] = Point::Zero();
    if (!present[20 + f]) continue;
    Point avg = Point::Zero();
    for (int k : ref::kFace[f]) avg += 0.25 * x[k];
    df[f] = x[20 + f] - avg;
    for (int e : ref::kFaceEdge[f])
      if (present[8 + e]) df[f] -= 0.5 * de[e];
  }
  // With finite terms, a term of weight 0 adds +-0 to a sum that started
  // at +0 and so is never -0: it changes nothing, and only the terms of
  // non-zero weight are added, in the same order (bit-identical). With a
  // non-finite term (0 * inf is NaN) every term is added, as written.
  bool finite = true;
  for (int a = 0; a < 8; ++a) finite = finite && x[a].allFinite();
  for (int e = 0; e < 12; ++e) finite = finite && de[e].allFinite();
  for (int f = 0; f < 6; ++f) finite = finite && df[f].allFinite();
  if (finite) {
    for (int l = 0; l < 27; ++l) {
      Point p = Point::Zero();
      for (int n = 0; n < kLattice.n_nz[l]; ++n) {
        const int q = kLattice.nz[l][n];
        if (!present[q]) continue;
        const double w = kLattice.w[l][q];
        if (q < 8)
          p += w * x[q];
        else if (q < 20)
          p += w * de[q - 8];
        else
          p += w * df[q - 20];
      }
      out[l] = p;
    }
  }
  for (int k = 0; k < 3 && !finite; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const double r = i - 1.0, s = j - 1.0, t = k - 1.0;
        Point p = Point::Zero();
        for (int a = 0; a < 8; ++a)
          p += base(ref::kCornerRst[a], r, s, t) * x[a];
        for (int e = 0; e < 12; ++e)
          if (present[8 + e]) p += base(ref::slot_rst(8 + e), r, s, t) * de[e];
        for (int f = 0; f < 6; ++f)
          if (present[20 + f])
            p += base(ref::slot_rst(20 + f), r, s, t) * df[f];
        out[lattice_index(i, j, k)] = p;
      }
  // present nodes exactly where they are (no rounding through the sums)
  for (int s = 0; s < 26; ++s)
    if (present[s]) {
      const auto c3 = ref::slot_rst(s);
      out[lattice_index(c3[0] + 1, c3[1] + 1, c3[2] + 1)] = x[s];
    }
  return out;
}

std::array<HexPoints, 8> transition_octants(const HexMesh& m, CellId c) {
  const auto L = transition_lattice(m, c);
  std::array<HexPoints, 8> oct;
  for (int o = 0; o < 8; ++o) {
    const int oi = o & 1, oj = (o >> 1) & 1, ok = (o >> 2) & 1;
    for (int a = 0; a < 8; ++a) {
      const auto& rc = ref::kCornerRst[a];
      oct[o][a] = L[lattice_index(oi + (rc[0] + 1) / 2, oj + (rc[1] + 1) / 2,
                                  ok + (rc[2] + 1) / 2)];
    }
  }
  return oct;
}

double transition_min_detj(const HexMesh& m, CellId c) {
  if (!m.is_transition(c)) return min_detj_centroid_gauss(m.cell_points(c));
  // the 8 octants' min_detj_centroid_gauss() at once (vectorized, the same
  // values), then their minimum in octant order as before
  const auto oct = transition_octants(m, c);
  std::array<double, 8> dj;
  hex_min_detj_centroid_gauss(oct, dj);
  double mn = std::numeric_limits<double>::infinity();
  for (const double d : dj)
    if (!(d >= mn)) mn = d;
  return mn;
}

SlotParents slot_parents(const HexCorners& q, int s) {
  SlotParents p;
  if (s < ref::kFirstMidFace) {
    p.count = 2;
    for (int i = 0; i < 2; ++i) p.node[i] = q[ref::kEdge[s - 8][i]];
  } else {
    p.count = 4;
    for (int i = 0; i < 4; ++i) p.node[i] = q[ref::kFace[s - 20][i]];
  }
  return p;
}

Point hanging_position(const HexMesh& m, const SlotParents& p) {
  if (p.count == 2) return 0.5 * (m.point(p.node[0]) + m.point(p.node[1]));
  Point x = Point::Zero();
  for (int i = 0; i < 4; ++i) x += 0.25 * m.point(p.node[i]);
  return x;
}

namespace {

bool same_set(const SlotParents& a, const SlotParents& b) {
  if (a.count != b.count) return false;
  for (int i = 0; i < a.count; ++i)
    if (std::find(b.node.begin(), b.node.begin() + b.count, a.node[i]) ==
        b.node.begin() + b.count)
      return false;
  return true;  // the parents of one slot are distinct nodes
}

}  // namespace

HangingNodes::HangingNodes(const HexMesh& m) {
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c) || !m.is_transition(c)) continue;
    for (int s = ref::kFirstMidEdge; s < ref::kSlots; ++s) {
      const NodeId v = m.slot(c, s);
      if (!v.is_valid()) continue;
      const SlotParents p = slot_parents(m.corners(c), s);
      auto& sets = sets_[v.idx()];
      if (std::none_of(sets.begin(), sets.end(),
                       [&](const SlotParents& q) { return same_set(p, q); }))
        sets.push_back(p);
    }
  }
  for (const auto& [v, sets] : sets_) nodes_.emplace_back(v);
  std::sort(nodes_.begin(), nodes_.end());
  std::set<std::uint32_t> active;
  for (NodeId v : nodes_)
    if (!resolve(v.idx(), active)) chosen_[v.idx()] = -1;  // final: none
}

// Depth first with the nodes being resolved in `active`: a set whose chain
// comes back to one of them is skipped for the next. Only successes are
// kept on the way down (a failure may be due to the nodes above).
bool HangingNodes::resolve(std::uint32_t v, std::set<std::uint32_t>& active) {
  if (auto it = chosen_.find(v); it != chosen_.end()) return it->second >= 0;
  if (active.count(v)) return false;
  active.insert(v);
  const auto& sets = sets_.at(v);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    bool ok = true;
    for (int k = 0; k < sets[i].count && ok; ++k) {
      const std::uint32_t p = sets[i].node[k].idx();
      if (sets_.count(p)) ok = resolve(p, active);
    }
    if (ok) {
      active.erase(v);
      chosen_[v] = static_cast<int>(i);
      return true;
    }
  }
  active.erase(v);
  return false;
}

const SlotParents& HangingNodes::parents(NodeId v) const {
  const int i = chosen_.at(v.idx());
  if (i < 0)
    throw TopologyError("hanging node " + std::to_string(v.idx() + 1) +
                        " depends on itself through every choice of parents "
                        "(staggered edges: broken 2:1 grading)");
  return sets_.at(v.idx())[static_cast<std::size_t>(i)];
}

}  // namespace tthex
