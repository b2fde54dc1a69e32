// tthex -- the parent of a pair (thesis Table 4.1's node order) and the
// midedge shift's re-centring of hanging nodes (eqs 4.1-4.3).
#include "hexmesh/coarsen/coarsen_detail.h"

namespace tthex {

// Builds the parent of a and b across a's face fa (conforming).
Stage Coarsener::Impl::plan(CellId a, int fa, Plan& p) {
  const HalfFaceId hb = m.opposite(half_face(a, fa));
  p.shared.clear();
  p.moves.clear();
  p.a = a;
  p.b = cell_of(hb);
  p.members[0] = a;
  p.members[1] = p.b;
  p.n_members = 2;
  p.centre = NodeId();
  p.fa = fa;
  p.fb = local_face(hb);
  const CellId b = p.b;
  if (m.slot(a, 20 + fa).is_valid() || m.slot(b, 20 + p.fb).is_valid())
    return kBinaryGrading;  // the shared face's centre would be inside
  std::array<int, 8> jb{};  // a's near corner k -> b's local index of it
  p.extra.fill(NodeId());
  if (const Stage s = plan_corners(p, jb); s != kNone) return s;
  if (const Stage s = staggered_edges(p); s != kNone) return s;
  plan_carried_slots(p, jb);
  if (const Stage s = plan_side_faces(p, jb); s != kNone) return s;
  if (opt.shift) plan_moves(p);
  return kNone;
}

// plan()'s steps, in its order.

// The parent's corners: a's far corners, b's far corners in place of the
// shared face's; the shared face's corners become the midedge nodes of the
// edges perpendicular to it (jb: a's near corner -> b's index of it).
Stage Coarsener::Impl::plan_corners(Plan& p, std::array<int, 8>& jb) {
  const CellId a = p.a, b = p.b;
  const int fa = p.fa;
  const HexCorners& ca = m.corners(a);
  const HexCorners& cb = m.corners(b);
  const int ax = fa / 2, bx = p.fb / 2;
  for (int k : ref::kFace[fa]) {
    const NodeId s = ca[k];
    const int j = local_index(cb, s);
    if (j < 0) return kFaceMatch;
    jb[k] = j;
    const int kf = partner(k, ax), jf = partner(j, bx);
    p.corners[kf] = ca[kf];
    p.corners[k] = cb[jf];
    // 4.7.4: no midedge node on the edges perpendicular to the shared face
    if (m.slot(a, 8 + ref::edge_of(k, kf)).is_valid() ||
        m.slot(b, 8 + ref::edge_of(j, jf)).is_valid())
      return kBinaryGrading;
    p.extra[ref::edge_of(k, kf)] = s;
    p.shared.push_back(s);
  }
  return kNone;
}

// No staggered edges: a new parent edge (x, y) with midedge s must not
// overlap another element's edge (s, z) whose midedge is x or y (two
// coarse edges offset by one fine edge). The transition elements stay
// conforming, but hanging-node constraints would depend on each other in
// a loop, so no solver deck with equations could be written.
Stage Coarsener::Impl::staggered_edges(const Plan& p) {
  const CellId a = p.a, b = p.b;
  const int fa = p.fa, ax = fa / 2;
  const HexCorners& ca = m.corners(a);
  for (int k : ref::kFace[fa]) {
    const int kf = partner(k, ax);
    const NodeId s = ca[k], x = p.corners[k], y = p.corners[kf];
    for (CellId e : m.cells_of(s)) {
      // only a transition element has midedge nodes
      if (e == a || e == b || !m.is_transition(e)) continue;
      const int ks = local_index(m.corners(e), s);
      if (ks < 0) continue;
      for (int ed = 0; ed < 12; ++ed) {
        if (ref::kEdge[ed][0] != ks && ref::kEdge[ed][1] != ks) continue;
        const NodeId mid = m.slot(e, 8 + ed);
        if (mid.is_valid() && (mid == x || mid == y)) return kGrading;
      }
    }
  }
  return kNone;
}

// Far-side edges and midface carry over from a; near side from b.
void Coarsener::Impl::plan_carried_slots(Plan& p,
                                         const std::array<int, 8>& jb) {
  const CellId a = p.a, b = p.b;
  const int fa = p.fa, bx = p.fb / 2;
  const int oa = ref::kOppositeFace[fa];
  const int ob = ref::kOppositeFace[p.fb];
  for (int e = 0; e < 12; ++e) {
    const int k1 = ref::kEdge[e][0], k2 = ref::kEdge[e][1];
    if (face_has(oa, k1) && face_has(oa, k2)) p.extra[e] = m.slot(a, 8 + e);
    if (face_has(fa, k1) && face_has(fa, k2)) {
      const int eb = ref::edge_of(partner(jb[k1], bx), partner(jb[k2], bx));
      p.extra[e] = m.slot(b, 8 + eb);
    }
  }
  p.extra[20 + oa - 8] = m.slot(a, 20 + oa);
  p.extra[20 + fa - 8] = m.slot(b, 20 + ob);
}

// The side faces: the shared edge's midedge node (from a or b, the same if
// both) becomes the side face's midface node.
Stage Coarsener::Impl::plan_side_faces(Plan& p, const std::array<int, 8>& jb) {
  const CellId a = p.a, b = p.b;
  const int fa = p.fa;
  const int oa = ref::kOppositeFace[fa];
  for (int lf = 0; lf < 6; ++lf) {
    if (lf == fa || lf == oa) continue;
    int k1 = -1, k2 = -1;
    for (int k : ref::kFace[fa])
      if (face_has(lf, k)) (k1 < 0 ? k1 : k2) = k;
    const NodeId na = m.slot(a, 8 + ref::edge_of(k1, k2));
    const NodeId nb = m.slot(b, 8 + ref::edge_of(jb[k1], jb[k2]));
    if (na.is_valid() && nb.is_valid() && na != nb) return kGrading;
    const NodeId n = na.is_valid() ? na : nb;
    if (m.slot(a, 20 + lf).is_valid()) return kGrading;
    // b's side face through the same shared edge
    for (int g = 0; g < 6; ++g)
      if (g != p.fb && face_has(g, jb[k1]) && face_has(g, jb[k2]) &&
          m.slot(b, 20 + g).is_valid())
        return kGrading;
    // a side face that is half boundary cannot be represented
    int gb = -1;
    for (int g = 0; g < 6; ++g)
      if (g != p.fb && face_has(g, jb[k1]) && face_has(g, jb[k2])) gb = g;
    if (m.is_boundary(half_face(a, lf)) != m.is_boundary(half_face(b, gb)))
      return kBoundaryMismatch;
    if (n.is_valid()) {
      p.extra[20 + lf - 8] = n;
      p.shared.push_back(n);
      // a midface node needs all 4 midedge nodes of its face
      for (int e : ref::kFaceEdge[lf])
        if (!p.extra[e].is_valid()) return kGrading;
    }
  }
  return kNone;
}

// The midedge shift (eqs 4.1-4.3): the shared face's nodes move to the
// midpoints of the parent's edges, the side faces' new midface nodes to
// their faces' centres.
void Coarsener::Impl::plan_moves(Plan& p) {
  const HexCorners& ca = m.corners(p.a);
  const int fa = p.fa, ax = fa / 2;
  const int oa = ref::kOppositeFace[fa];
  for (int k : ref::kFace[fa]) {
    const int kf = partner(k, ax);
    p.moves.emplace_back(ca[k],
                         slot_position(m, p.corners, 8 + ref::edge_of(k, kf)));
  }
  for (int lf = 0; lf < 6; ++lf) {
    const NodeId n = p.extra[20 + lf - 8];
    if (lf == fa || lf == oa || !n.is_valid()) continue;
    p.moves.emplace_back(n, slot_position(m, p.corners, 20 + lf));
  }
}

// Re-centres the hanging nodes of transition elements having a moved node
// as a corner; appends what moved. False when a boundary node would leave
// its plane or the cascade does not settle.
bool Coarsener::Impl::recentre(std::vector<NodeId>& moved) {
  for (std::size_t w = 0; w < moved.size(); ++w) {
    if (moved.size() > 256) return false;
    const NodeId v = moved[w];
    std::vector<CellId>& cells = rc_cells_;
    cells.assign(m.cells_of(v).begin(), m.cells_of(v).end());
    for (CellId d : cells) {
      if (!m.is_transition(d)) continue;
      const int k = local_index(m.corners(d), v);
      if (k < 0) continue;
      auto place = [&](NodeId n, const Point& x) {
        if (m.point(n) == x) return true;
        if (surf.on_surface(n) && !on_plane_of_star(n, x)) return false;
        m.set_point(n, x);
        moved.push_back(n);
        return true;
      };
      for (int e = 0; e < 12; ++e) {
        const NodeId n = m.slot(d, 8 + e);
        if (!n.is_valid() || (ref::kEdge[e][0] != k && ref::kEdge[e][1] != k))
          continue;
        if (!place(n, slot_position(m, m.corners(d), 8 + e))) return false;
      }
      for (int f = 0; f < 6; ++f) {
        const NodeId n = m.slot(d, 20 + f);
        if (!n.is_valid() || !face_has(f, k)) continue;
        if (!place(n, slot_position(m, m.corners(d), 20 + f))) return false;
      }
    }
  }
  return true;
}

// Every element that has v as a hanging (optional) node still has it at
// its edge's midpoint / face's centre.
bool Coarsener::Impl::hanging_in_place(NodeId v) {
  Plan none;
  none.n_members = 0;
  return hanging_in_place(v, m.point(v), none);
}

// The same with v at x, the plan's cells left out.
bool Coarsener::Impl::hanging_in_place(NodeId v, const Point& x,
                                       const Plan& skip) {
  for (CellId d : m.cells_of(v)) {
    if (skip.member(d)) continue;
    const HexCorners& q = m.corners(d);
    for (int s = 8; s < 26; ++s) {
      if (m.slot(d, s) != v) continue;
      const SlotParents ps = slot_parents(q, s);
      const Point want = hanging_position(m, ps);
      // the edge's length / the face's diagonal (kFace corners 0 and 2)
      const double len =
          (m.point(ps.node[0]) - m.point(ps.node[ps.count == 2 ? 1 : 2]))
              .norm();
      if ((x - want).norm() > 1e-12 * len) return false;
    }
  }
  return true;
}

}  // namespace tthex
