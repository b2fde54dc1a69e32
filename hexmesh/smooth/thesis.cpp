// tthex -- the thesis's smoothers (3.1.3): isoparametric smoothing (eq 3.1),
// Skew Rotate and AR Fix. Every move goes through Engine::try_move (the
// thesis's element verification with revert).
#include "core/reference_hex.h"
#include "hexmesh/quality/report.h"
#include "hexmesh/smooth/smooth_detail.h"

#include <cmath>
#include <numbers>

namespace tthex::smooth_detail {

// Eq 3.1: x' = 1/(3 NE) * sum_{NE} (w (x_A + x_B + x_C) + 3 (1 - w) x_D),
// x_A..x_C the node's three edge neighbours in each incident element, x_D
// the element's corner opposite to it. The weights sum to one for every w,
// so w = 0 averages the opposite corners and w = 1 the edge neighbours.
void iso_sweep(Engine& e, const std::vector<std::vector<NodeId>>& colours,
               double w, std::vector<Scratch>& s, std::vector<Counters>& k) {
  const HexMesh& m = e.mesh();
  const CornerTables& t = corner_tables();
  for_colours(colours, 0, s, k, [&](NodeId v, Scratch& sc, Counters& kc) {
    Point sum = Point::Zero();
    int ne = 0;
    for (CellId c : m.cells_of(v)) {
      const auto& q = m.corners(c);
      int a = 0;
      while (a < 8 && q[a] != v) ++a;
      if (a == 8) continue;
      const Point abc = m.point(q[t.nbr[a][0]]) + m.point(q[t.nbr[a][1]]) +
                        m.point(q[t.nbr[a][2]]);
      sum += w * abc + 3 * (1 - w) * m.point(q[t.opp[a]]);
      ++ne;
    }
    if (ne == 0) return;
    const Point target = e.project_point(v, sum / (3.0 * ne));
    e.try_move(&v, &target, 1, sc, kc);
  });
}

namespace {

// Jacobian columns at the centroid (d x / d r, s, t).
Mat3 centroid_jacobian(const HexPoints& x) {
  return HexJacobian(x).at(0, 0, 0);
}

// Moves the corners of cell c by d[a] (a = 0..7) as one guarded move.
void move_cell(Engine& e, CellId c, const std::array<Point, 8>& d, Scratch& s,
               Counters& k) {
  const auto& q = e.mesh().corners(c);
  std::array<NodeId, 8> nodes;
  std::array<Point, 8> targets;
  int n = 0;
  for (int a = 0; a < 8; ++a) {
    if (!e.movable(q[a])) continue;
    nodes[n] = q[a];
    targets[n] = e.project_point(q[a], e.mesh().point(q[a]) + d[a]);
    ++n;
  }
  if (n) e.try_move(nodes.data(), targets.data(), n, s, k);
}

}  // namespace

// Skew Rotate: for an element whose worst KK skew angle (between two
// centroid Jacobian columns j_a, j_b) is outside the thesis's range
// (hex_acceptable_range("kk_skew_max_deg")), the two
// faces across direction b are moved in opposite directions parallel to
// themselves (along j_a) until j_b is orthogonal to j_a: every corner moves
// by s_b * Delta with Delta = -(j_b . u_a) u_a, u_a = j_a / |j_a|
// (s_b = +-1 its side), which changes j_b by exactly Delta.
void skew_rotate_sweep(Engine& e, Scratch& s, Counters& k) {
  HexMesh& m = e.mesh();
  const double lo = std::cos(hex_acceptable_range("kk_skew_max_deg")->hi *
                             std::numbers::pi / 180.0);
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c) || !e.cell_ok(c)) continue;
    const Mat3 j = centroid_jacobian(m.cell_points(c));
    int best_a = -1, best_b = -1;
    double worst = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b) {
        const double cs =
            j.col(a).dot(j.col(b)) / (j.col(a).norm() * j.col(b).norm());
        if (std::abs(cs) > -lo && std::abs(cs) > worst) {
          worst = std::abs(cs);
          best_a = a;
          best_b = b;
        }
      }
    if (best_a < 0) continue;
    // move the faces across the longer column's partner: keep the longer
    // column as the reference direction
    if (j.col(best_b).norm() > j.col(best_a).norm()) std::swap(best_a, best_b);
    const Point ua = j.col(best_a).normalized();
    const Point delta = -(j.col(best_b).dot(ua)) * ua;
    std::array<Point, 8> d;
    for (int a = 0; a < 8; ++a) d[a] = ref::kCornerRst[a][best_b] * delta;
    move_cell(e, c, d, s, k);
  }
}

// AR Fix: for an element whose KK aspect ratio r = |j_i| / |j_j| (longest
// over shortest centroid Jacobian column) exceeds the thesis's bound (the
// upper end of hex_acceptable_range("kk_aspect_ratio_max")), the faces across i
// move towards each other and those across j apart until the ratio is 2:
// j_i scales by sqrt(2 / r), j_j by sqrt(r / 2); a corner moves by
// s_i (f_i - 1) j_i + s_j (f_j - 1) j_j.
void ar_fix_sweep(Engine& e, Scratch& s, Counters& k) {
  HexMesh& m = e.mesh();
  const double max_ratio = hex_acceptable_range("kk_aspect_ratio_max")->hi;
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c) || !e.cell_ok(c)) continue;
    const Mat3 j = centroid_jacobian(m.cell_points(c));
    int li = 0, si = 0;
    for (int a = 1; a < 3; ++a) {
      if (j.col(a).norm() > j.col(li).norm()) li = a;
      if (j.col(a).norm() < j.col(si).norm()) si = a;
    }
    const double r = j.col(li).norm() / j.col(si).norm();
    if (!(r > max_ratio)) continue;
    const double fl = std::sqrt(2.0 / r), fs = std::sqrt(r / 2.0);
    std::array<Point, 8> d;
    for (int a = 0; a < 8; ++a)
      d[a] = ref::kCornerRst[a][li] * (fl - 1) * j.col(li) +
             ref::kCornerRst[a][si] * (fs - 1) * j.col(si);
    move_cell(e, c, d, s, k);
  }
}

}  // namespace tthex::smooth_detail
