// tthex -- a merge's verification: preverification of the reshaped
// neighbours, the merge inside an edit (apply), the boundary surface.
#include "hexmesh/coarsen/coarsen_detail.h"

namespace tthex {

// Verification of the neighbours that the plan's moves reshape, without
// editing the mesh: most refusals happen here, cheaply. The worst scaled
// Jacobian among them (and the parent's) is an estimate of the final one;
// apply() verifies again with the cascade and the octants. Lazily, a batch
// at a time: preverify_begin() finds the cells, preverify_step() judges
// the next batch and lowers the estimate; the estimate so far bounds the
// final worst quality from above (p.bound()), unless a move can cascade.
void Coarsener::Impl::preverify_begin(Plan& p) {
  p.estimate = p.parent_sj;
  p.pv_next = 0;
  p.out = false;
  // the cells around the moved nodes, in order of first appearance; their
  // corners and then their points are requested from memory all at once
  // (on a big mesh they are far apart, and each one a cache miss)
  seen_.clear();
  for (const auto& [v, x] : p.moves) {
    (void)x;
    for (CellId d : m.cells_of(v))
      if (!p.member(d) && seen_.insert(d))
        __builtin_prefetch(m.corners(d).data());
  }
  const std::vector<CellId>& seen = seen_.items();
  p.pv_cells.assign(seen.begin(), seen.end());
  p.pv_sub.assign(seen.size(), {-1, -1, -1, -1, -1, -1, -1, -1});
  p.pv_pts.resize(seen.size());
  p.pv_sj.resize(seen.size());
  // A moved node that is a transition element's corner moves that
  // element's hanging nodes too (recentre()): cells beyond those seen here
  // change, and those seen here may change again, either way.
  p.cascade = false;
  for (std::size_t j = 0; j < p.moves.size(); ++j) {
    const NodeId v = p.moves[j].first;
    for (CellId d : m.cells_of(v)) {
      if (p.member(d)) continue;
      const int k = local_index(m.corners(d), v);
      if (k < 0) continue;
      p.pv_sub[seen_.index_of(d)][k] = static_cast<std::int8_t>(j);
      if (opt.shift && m.is_transition(d)) p.cascade = true;
    }
  }
  for (CellId d : seen)
    for (NodeId u : m.corners(d)) __builtin_prefetch(m.point(u).data());
}

// Judges the next kBatch cells (their scaled Jacobians computed at once,
// vectorized, then judged in order as one by one).
Stage Coarsener::Impl::preverify_step(Plan& p) {
  constexpr std::size_t kBatch = 8;
  const std::size_t i0 = p.pv_next;
  const std::size_t i1 = std::min(p.pv_cells.size(), i0 + kBatch);
  for (std::size_t i = i0; i < i1; ++i) {
    HexPoints& pts = p.pv_pts[i];
    pts = m.cell_points(p.pv_cells[i]);
    const auto& sub = p.pv_sub[i];
    for (int k = 0; k < 8; ++k)
      if (sub[k] >= 0) pts[k] = p.moves[sub[k]].second;
  }
  hex_scaled_jacobians(std::span(p.pv_pts).subspan(i0, i1 - i0),
                       std::span(p.pv_sj).subspan(i0, i1 - i0));
  p.pv_next = i1;
  for (std::size_t i = i0; i < i1; ++i) {
    // scaled Jacobian first: when it is positive every corner det J is,
    // and the wedge test (det J <= 0 at a corner) cannot fire
    const double sj = p.pv_sj[i];
    if (!(sj > 0) && is_wedge(p.pv_pts[i]))
      if (const Stage s = fail(p, kWedge, sj); s != kNone) return s;
    if (!(sj > opt.min_scaled_jacobian))
      if (const Stage s = fail(p, kDistorted, sj); s != kNone) return s;
    // (det J at the Gauss points is checked by apply(), for survivors)
    p.estimate = std::min(p.estimate, sj);
  }
  return kNone;
}

// Without a cascade, apply() refuses a plan whose move takes a node away
// from its place as another element's hanging node (hanging_in_place()),
// unless the node is removed (it is no other element's corner); found
// here without the edit. With a cascade, apply() decides.
bool Coarsener::Impl::moves_keep_hanging_nodes(const Plan& p) {
  if (p.cascade) return true;
  for (const auto& [v, x] : p.moves) {
    bool corner = false;  // of an element other than a and b: it stays
    for (CellId d : m.cells_of(v))
      if (!p.member(d) && local_index(m.corners(d), v) >= 0) {
        corner = true;
        break;
      }
    if (corner && !hanging_in_place(v, x, p)) return false;
  }
  return true;
}

// Whether preverify_step(p) computed hex_scaled_jacobian(x) of cell c.
bool Coarsener::Impl::preverified(const Plan& p, CellId c, const HexPoints& x,
                                  double& sj) {
  for (std::size_t i = 0; i < p.pv_next; ++i)
    if (p.pv_cells[i] == c &&
        std::memcmp(p.pv_pts[i].data(), x.data(), sizeof x) == 0) {
      sj = p.pv_sj[i];
      return true;
    }
  return false;
}

// surf.update(m, cells), skipped when it has nothing to remove or add (it
// would change nothing); `changed` is set when the surface was updated.
bool Coarsener::Impl::surf_update(const std::vector<CellId>& cells,
                                  bool& changed) {
  for (CellId c : cells)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      if (surf.has_face(h) || (m.is_alive(c) && m.is_boundary(h))) {
        changed = true;
        return surf.update(m, cells);
      }
    }
  return true;
}

// Applies the plan inside an edit. Returns the failing stage or kNone and
// the quality; the caller commits or rolls back. surf_changed: whether the
// boundary surface was updated (else it is exactly as before).
Stage Coarsener::Impl::apply(const Plan& p, std::vector<CellId>& touched,
                             double& parent_sj, double& min_sj,
                             bool& surf_changed) {
  surf_changed = false;
  collect_partners(p);
  if (p.n_members == 2)
    merge_pair(p);
  else
    merge_block(p);
  remove_orphan_nodes(p, touched);
  m.relink_cells(touched);
  if (!grading_kept(p, touched)) return kGrading;
  if (!surf_update(touched, surf_changed)) return kBoundarySurface;
  // A moved node may be a corner of an older parent: keep that parent's
  // hanging nodes on its straight edges / face centres (a cascade).
  std::vector<NodeId>& moved = moved_;
  if (opt.shift && !recentre(moved)) return kBoundaryPlane;
  for (NodeId v : moved)
    if (!hanging_in_place(v)) return kGrading;
  return verify_cells(p, touched, parent_sj, min_sj);
}

// apply()'s steps, in its order.

// The faces linked to a or b (other than each other), which must stay
// linked: into partners_.
void Coarsener::Impl::collect_partners(const Plan& p) {
  std::vector<HalfFaceId>& partners = partners_;
  partners.clear();
  for (int i = 0; i < p.n_members; ++i)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(p.members[i], lf);
      if (const NcFace* nc = m.nc_face(h)) {
        for (int j = 0; j < nc->count; ++j) partners.push_back(nc->slaves[j]);
      } else if (m.opposite(h).is_valid() &&
                 !p.member(cell_of(m.opposite(h)))) {
        partners.push_back(m.opposite(h));
      }
    }
}

// A block's merge: a becomes the parent, the other members are removed
// (their nodes pass to a), an 8-block's centre node goes, the plan's moves
// are made; the moved nodes into moved_.
void Coarsener::Impl::merge_block(const Plan& p) {
  const CellId a = p.a;
  bcells_.clear();
  for (int i = 1; i < p.n_members; ++i)
    for (NodeId v : m.corners(p.members[i]))
      bcells_.emplace_back(v, p.members[i]);
  m.set_corners(a, p.corners);
  for (int s = 8; s < 26; ++s) m.set_slot(a, s, p.extra[s - 8]);
  for (int i = 1; i < p.n_members; ++i) m.remove_cell(p.members[i]);
  for (const auto& [v, d] : bcells_) m.replace_incident(v, d, a);
  if (p.centre.is_valid()) {
    m.remove_incident(p.centre, a);
    m.remove_node(p.centre);
  }
  std::vector<NodeId>& moved = moved_;
  moved.clear();
  for (const auto& [v, x] : p.moves) {
    m.set_point(v, x);
    moved.push_back(v);
  }
}

// a becomes the parent, b is removed (its nodes pass to a), the plan's
// moves are made; the moved nodes into moved_.
void Coarsener::Impl::merge_pair(const Plan& p) {
  const CellId a = p.a, b = p.b;
  std::vector<NodeId>& bnodes = bnodes_;
  bnodes.clear();
  for (int s = 0; s < 26; ++s)
    if (m.slot(b, s).is_valid()) bnodes.push_back(m.slot(b, s));
  m.set_corners(a, p.corners);
  for (int s = 8; s < 26; ++s) m.set_slot(a, s, p.extra[s - 8]);
  m.remove_cell(b);
  for (NodeId v : bnodes) m.replace_incident(v, b, a);
  std::vector<NodeId>& moved = moved_;
  moved.clear();
  for (const auto& [v, x] : p.moves) {
    m.set_point(v, x);
    moved.push_back(v);
  }
}

// C6: nodes that are no element's corner any more are removed; touched
// becomes the plan's cells and every cell that lost such a node.
void Coarsener::Impl::remove_orphan_nodes(const Plan& p,
                                          std::vector<CellId>& touched) {
  const CellId a = p.a;
  touched.assign(p.members.begin(), p.members.begin() + p.n_members);
  for (int s = 8; s < 26; ++s) {
    const NodeId v = m.slot(a, s);
    if (!v.is_valid()) continue;
    bool corner = false;
    for (CellId d : m.cells_of(v))
      if (local_index(m.corners(d), v) >= 0) corner = true;
    if (corner) continue;
    std::vector<CellId>& users = users_;
    users.assign(m.cells_of(v).begin(), m.cells_of(v).end());
    for (CellId d : users) {
      for (int k = 8; k < 26; ++k)
        if (m.slot(d, k) == v) m.set_slot(d, k, NodeId());
      m.remove_incident(v, d);
      if (std::find(touched.begin(), touched.end(), d) == touched.end())
        touched.push_back(d);
    }
    m.remove_node(v);
  }
}

// After relinking: the partners are still linked, every graded face around
// keeps a legal 2- or 4-way pattern, conforming faces match, and the
// parent's edges carry their midedge nodes in every cell.
bool Coarsener::Impl::grading_kept(const Plan& p,
                                   const std::vector<CellId>& touched) {
  for (HalfFaceId h : partners_)
    if (m.is_boundary(h)) return false;
  // every graded face around keeps a legal 2- or 4-way pattern
  for (CellId d : touched)
    if (m.is_alive(d))
      for (int lf = 0; lf < 6; ++lf)
        if (m.is_master(half_face(d, lf)) && !m.legal_master_pattern(d, lf))
          return false;
  return conforming_faces_match(touched) && parent_edges_carry_midedges(p);
}

// Conforming faces of the touched cells carry the same optional nodes on
// both sides.
bool Coarsener::Impl::conforming_faces_match(
    const std::vector<CellId>& touched) {
  for (CellId d : touched) {
    if (!m.is_alive(d)) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(d, lf);
      const HalfFaceId o = m.opposite(h);
      // conforming faces carry the same optional nodes on both sides
      if (o.is_valid() && !m.is_master(o) && !m.is_slave(h)) {
        const CellId e = cell_of(o);
        for (int i = 0; i < 4; ++i) {
          const auto qh = m.face_corners(h);
          const int k1 = local_index(m.corners(d), qh[i]);
          const int k2 = local_index(m.corners(d), qh[(i + 1) % 4]);
          const int l1 = local_index(m.corners(e), qh[i]);
          const int l2 = local_index(m.corners(e), qh[(i + 1) % 4]);
          if (m.slot(d, 8 + ref::edge_of(k1, k2)) !=
              m.slot(e, 8 + ref::edge_of(l1, l2)))
            return false;
        }
        if (m.slot(d, 20 + lf) != m.slot(e, 20 + local_face(o))) return false;
      }
    }
  }
  return true;
}

// Every other cell on a parent edge carries its midedge node.
bool Coarsener::Impl::parent_edges_carry_midedges(const Plan& p) {
  const CellId a = p.a;
  for (int e = 0; e < 12; ++e) {
    const NodeId n1 = p.corners[ref::kEdge[e][0]];
    const NodeId n2 = p.corners[ref::kEdge[e][1]];
    const NodeId mid = m.slot(a, 8 + e);
    for (CellId d : m.cells_of(n1)) {
      if (d == a) continue;
      const int k1 = local_index(m.corners(d), n1);
      const int k2 = local_index(m.corners(d), n2);
      if (k1 < 0 || k2 < 0) continue;
      const int ed = ref::edge_of(k1, k2);
      if (ed >= 0 && m.slot(d, 8 + ed) != mid) return false;
    }
  }
  return true;
}

// 4.7.7: verification of the parent and of every neighbour whose shape
// changed: those around a moved node, and those whose optional nodes
// changed (their piecewise geometry). The others are as they were.
Stage Coarsener::Impl::verify_cells(const Plan& p,
                                    const std::vector<CellId>& touched,
                                    double& parent_sj, double& min_sj) {
  check_.clear();
  check_.insert(p.a);
  for (NodeId v : moved_)
    for (CellId d : m.cells_of(v)) check_.insert(d);
  for (CellId d : touched)
    if (m.is_alive(d)) check_.insert(d);
  return judge_checked(p, parent_sj, min_sj);
}

// The cells of check_ judged by verify_floor_: the floor, or in a repair's
// merge the floor lowered by the margin, where a wedge or an inverted cell
// above it is let through too (the smoothing may lift it; the repair
// judges again by the floor).
Stage Coarsener::Impl::judge_checked(const Plan& p, double& parent_sj,
                                     double& min_sj) {
  const CellId a = p.a;
  const std::vector<CellId>& check = check_.items();
  const bool lenient = verify_floor_ < opt.min_scaled_jacobian;
  min_sj = 1;
  parent_sj = 1;
  check_scaled_jacobians(p);
  // judged in order, cell by cell; det J at the centroid and Gauss points
  // in batches (vectorized), computed a batch ahead of its use
  const std::size_t nc = check.size();
  constexpr std::size_t kBatch = 8;
  ck_dj_.resize(nc);
  for (std::size_t i = 0; i < nc; ++i) {
    if (i % kBatch == 0) {
      const std::size_t len = std::min(kBatch, nc - i);
      hex_min_detj_centroid_gauss(std::span(ck_pts_).subspan(i, len),
                                  std::span(ck_dj_).subspan(i, len));
    }
    // the corner hex (thesis) and, for a transition element, each of its
    // octants, which a solver integrates separately
    const CellId d = check[i];
    const HexPoints& x = ck_pts_[i];
    const double sj = ck_sj_[i];
    const bool let_through = lenient && sj > verify_floor_;
    if (!(sj > 0) && !let_through && is_wedge(x))
      return kWedge;  // see preverify()
    if (!(sj > verify_floor_)) return kDistorted;
    double dj = ck_dj_[i];
    if (m.is_transition(d)) dj = std::min(dj, transition_min_detj(m, d));
    if (!(dj > 0) && !let_through) return kInverted;
    min_sj = std::min(min_sj, sj);
    if (d == a) parent_sj = sj;
  }
  return kNone;
}

// The corner hexes' points and scaled Jacobians of check_'s cells, into
// ck_pts_ and ck_sj_: preverify()'s where it had the cell with
// bit-identical points, the others computed at once.
void Coarsener::Impl::check_scaled_jacobians(const Plan& p) {
  const std::vector<CellId>& check = check_.items();
  const std::size_t nc = check.size();
  ck_pts_.resize(nc);
  ck_sj_.resize(nc);
  miss_pts_.clear();
  miss_at_.clear();
  for (std::size_t i = 0; i < nc; ++i) {
    ck_pts_[i] = m.cell_points(check[i]);
    if (!preverified(p, check[i], ck_pts_[i], ck_sj_[i])) {
      miss_pts_.push_back(ck_pts_[i]);
      miss_at_.push_back(i);
    }
  }
  miss_sj_.resize(miss_pts_.size());
  hex_scaled_jacobians(miss_pts_, miss_sj_);
  for (std::size_t k = 0; k < miss_at_.size(); ++k)
    ck_sj_[miss_at_[k]] = miss_sj_[k];
}

}  // namespace tthex
