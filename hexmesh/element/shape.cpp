#include "hexmesh/element/shape.h"

#include "core/error.h"
#include "core/reference_hex.h"

#include <cmath>
#include <string>

namespace tthex {

namespace {

struct Tables {
  std::array<std::array<int, 2>, 12> edge_faces{};   // faces containing edge
  std::array<std::array<int, 3>, 8> corner_edges{};  // edges at a corner
  std::array<std::array<int, 3>, 8> corner_faces{};  // faces at a corner
  std::array<std::array<int, 3>, 26> rst{};
  constexpr Tables() {
    std::array<int, 12> ne{};
    for (int f = 0; f < 6; ++f)
      for (int e : ref::kFaceEdge[f]) edge_faces[e][ne[e]++] = f;
    std::array<int, 8> nc{};
    for (int e = 0; e < 12; ++e)
      for (int c : ref::kEdge[e]) corner_edges[c][nc[c]++] = e;
    std::array<int, 8> nf{};
    for (int f = 0; f < 6; ++f)
      for (int c : ref::kFace[f]) corner_faces[c][nf[c]++] = f;
    for (int s = 0; s < 26; ++s) rst[s] = ref::slot_rst(s);
  }
};
constexpr Tables kT;

inline void factor(double x, int c, double& f, double& df) {
  if (c == 0) {
    f = 1.0 - std::abs(x);
    df = x >= 0 ? -1.0 : 1.0;
  } else {
    f = 0.5 * (1.0 + c * x);
    df = 0.5 * c;
  }
}

std::vector<QuadPoint> make_rule(unsigned dirs) {
  const double g = 0.57735026918962576451;                    // 1/sqrt(3)
  std::array<std::vector<std::pair<double, double>>, 3> pts;  // (x, w)
  for (int d = 0; d < 3; ++d) {
    if (dirs & (1u << d)) {
      for (double c : {-0.5, 0.5})
        for (double x : {-g, g}) pts[d].push_back({c + 0.5 * x, 0.5});
    } else {
      pts[d] = {{-g, 1.0}, {g, 1.0}};
    }
  }
  std::vector<QuadPoint> q;
  for (const auto& [t, wt] : pts[2])
    for (const auto& [s, ws] : pts[1])
      for (const auto& [r, wr] : pts[0]) q.push_back({r, s, t, wr * ws * wt});
  return q;
}

}  // namespace

SlotMask slot_mask(const HexMesh& m, CellId c) {
  SlotMask mask = kCornerMask;
  if (!m.is_transition(c)) return mask;
  for (int s = 8; s < 26; ++s)
    if (m.slot(c, s).is_valid()) mask |= 1u << s;
  return mask;
}

bool is_legal_slot_mask(SlotMask mask) {
  if ((mask & kCornerMask) != kCornerMask || (mask & ~kAllSlotsMask))
    return false;
  for (int f = 0; f < 6; ++f) {
    if (!(mask & (1u << (20 + f)))) continue;
    for (int e : ref::kFaceEdge[f])
      if (!(mask & (1u << (8 + e)))) return false;
  }
  return true;
}

void transition_shape(SlotMask mask, double r, double s, double t,
                      ShapeValues& out) {
  const double x[3] = {r, s, t};
  for (int k = 0; k < 26; ++k) {
    if (!(mask & (1u << k))) {
      out.n[k] = 0;
      out.dn[k] = {0, 0, 0};
      continue;
    }
    double f[3], df[3];
    for (int d = 0; d < 3; ++d) factor(x[d], kT.rst[k][d], f[d], df[d]);
    out.n[k] = f[0] * f[1] * f[2];
    out.dn[k] = {df[0] * f[1] * f[2], f[0] * df[1] * f[2], f[0] * f[1] * df[2]};
  }
  if ((mask & ~kCornerMask) == 0) return;
  auto sub = [&](int k, int from, double w) {
    out.n[k] -= w * out.n[from];
    for (int d = 0; d < 3; ++d) out.dn[k][d] -= w * out.dn[from][d];
  };
  // faces: N_f = B_f; edges next; corners last (they use final N_e, N_f)
  for (int e = 0; e < 12; ++e) {
    if (!(mask & (1u << (8 + e)))) continue;
    for (int f : kT.edge_faces[e])
      if (mask & (1u << (20 + f))) sub(8 + e, 20 + f, 0.5);
  }
  for (int c = 0; c < 8; ++c) {
    for (int e : kT.corner_edges[c])
      if (mask & (1u << (8 + e))) sub(c, 8 + e, 0.5);
    for (int f : kT.corner_faces[c])
      if (mask & (1u << (20 + f))) sub(c, 20 + f, 0.25);
  }
}

unsigned kink_directions(SlotMask mask) {
  unsigned dirs = 0;
  for (int k = 8; k < 26; ++k)
    if (mask & (1u << k))
      for (int d = 0; d < 3; ++d)
        if (kT.rst[k][d] == 0) dirs |= 1u << d;
  return dirs;
}

std::span<const QuadPoint> transition_quadrature(SlotMask mask) {
  static const std::array<std::vector<QuadPoint>, 8> rules = [] {
    std::array<std::vector<QuadPoint>, 8> r;
    for (unsigned d = 0; d < 8; ++d) r[d] = make_rule(d);
    return r;
  }();
  return rules[kink_directions(mask)];
}

ElementBasis element_basis(const HexMesh& m, CellId c) {
  ElementBasis b;
  const SlotMask mask = slot_mask(m, c);
  std::array<Point, 26> x;
  for (int s = 0; s < 26; ++s) {
    if (!(mask & (1u << s))) continue;
    b.slot[b.n] = s;
    b.node[b.n] = m.slot(c, s);
    x[b.n] = m.point(b.node[b.n]);
    ++b.n;
  }
  const auto rule = transition_quadrature(mask);
  b.qp.resize(rule.size());
  ShapeValues sv;
  for (std::size_t q = 0; q < rule.size(); ++q) {
    transition_shape(mask, rule[q].r, rule[q].s, rule[q].t, sv);
    Mat3 j = Mat3::Zero();  // j(i, d) = dx_i / dxi_d
    for (int i = 0; i < b.n; ++i) {
      const auto& d = sv.dn[b.slot[i]];
      j.col(0) += d[0] * x[i];
      j.col(1) += d[1] * x[i];
      j.col(2) += d[2] * x[i];
    }
    const double det = j.determinant();
    if (!(det > 0))
      throw InvalidInput("hex " + std::to_string(c.idx() + 1) +
                         ": det J = " + std::to_string(det) +
                         " <= 0 at a quadrature point (inverted element)");
    const Mat3 jinv_t = j.inverse().transpose();
    auto& p = b.qp[q];
    p.wdet = rule[q].w * det;
    b.volume += p.wdet;
    for (int i = 0; i < b.n; ++i) {
      const auto& d = sv.dn[b.slot[i]];
      const Eigen::Vector3d g = jinv_t * Eigen::Vector3d(d[0], d[1], d[2]);
      p.n[i] = sv.n[b.slot[i]];
      p.dndx[i] = {g[0], g[1], g[2]};
    }
  }
  return b;
}

}  // namespace tthex
