// tthex -- 4- and 8-element coarsening (the thesis's future work, its GITTH
// codes 4 and 8, Figure 4.1): the 2 x 2 block of hexes around an edge of a
// node, or the 2 x 2 x 2 block around the node, merged into one parent under
// the pair's rules (boundary, material, generation, 2:1 grading,
// verification, exact rollback).
#include "hexmesh/coarsen/coarsen_detail.h"

namespace tthex {

namespace {

using Coord = std::array<int, 3>;

int at(const Coord& c) { return lattice_index(c[0], c[1], c[2]); }

// Puts node u at lattice point c; false when the point holds another node
// or u sits elsewhere already (not a block).
bool put(std::array<NodeId, 27>& lat, const Coord& c, NodeId u) {
  for (int i = 0; i < 27; ++i)
    if (lat[i] == u) return i == at(c);
  if (lat[at(c)].is_valid()) return false;
  lat[at(c)] = u;
  return true;
}

Coord coord_of(const std::array<NodeId, 27>& lat, NodeId u) {
  for (int i = 0; i < 27; ++i)
    if (lat[i] == u) return {i % 3, (i / 3) % 3, i / 9};
  return {-1, -1, -1};
}

// The lattice point of the parent's slot s spanning [lo, hi] per axis; -1
// in a coordinate when the slot's point is not on the lattice (the middle
// of a one-cell-thin axis).
Coord slot_coord(int s, const Coord& lo, const Coord& hi) {
  const std::array<int, 3> r = ref::slot_rst(s);
  Coord c{};
  for (int a = 0; a < 3; ++a) {
    if (r[a] != 0) {
      c[a] = r[a] < 0 ? lo[a] : hi[a];
    } else {
      c[a] = hi[a] - lo[a] == 2 ? lo[a] + 1 : -1;
    }
  }
  return c;
}

}  // namespace

// The block's cells in a 3x3x3 lattice of nodes in the frame of its lowest
// cell (the parent): v at (1,1,1), that cell's corner k at 1 + (rst_k -
// rst_v) / 2 per axis. A cell sharing a conforming face with a placed one
// takes the octant across that face. lo/hi: the parent's span per axis.
Stage Coarsener::Impl::place_block(NodeId v, NodeId w, int n, Plan& p,
                                   std::array<NodeId, 27>& lat, Coord& lo,
                                   Coord& hi) {
  lat.fill(NodeId());
  std::array<Coord, 8> oct{};
  std::array<bool, 8> placed{};
  const CellId c0 = p.members[0];
  const int k0 = local_index(m.corners(c0), v);
  for (int k = 0; k < 8; ++k) {
    Coord c{};
    for (int a = 0; a < 3; ++a)
      c[a] = 1 + (ref::kCornerRst[k][a] - ref::kCornerRst[k0][a]) / 2;
    if (!put(lat, c, m.corners(c0)[k])) return kFaceMatch;
  }
  for (int a = 0; a < 3; ++a) oct[0][a] = ref::kCornerRst[k0][a] > 0 ? 0 : 1;
  placed[0] = true;
  for (int round = 1; round < n; ++round) {
    bool progress = false;
    for (int i = 1; i < n; ++i) {
      if (placed[i]) continue;
      const CellId d = p.members[i];
      for (int lf = 0; lf < 6 && !placed[i]; ++lf) {
        const HalfFaceId h = half_face(d, lf);
        const HalfFaceId o = m.opposite(h);
        if (!o.is_valid() || m.is_master(h) || m.is_slave(h) || m.is_master(o))
          continue;
        int j = 0;
        while (j < n && (!placed[j] || p.members[j] != cell_of(o))) ++j;
        if (j == n) continue;
        // the face's 4 nodes are placed (j's); they share one coordinate
        std::array<Coord, 4> fc{};
        for (int q = 0; q < 4; ++q)
          fc[q] = coord_of(lat, m.corners(d)[ref::kFace[lf][q]]);
        int ax = -1;
        for (int a = 0; a < 3; ++a)
          if (fc[0][a] == 1 && fc[1][a] == 1 && fc[2][a] == 1 && fc[3][a] == 1)
            ax = a;
        if (ax < 0 || fc[0][0] < 0 || fc[1][0] < 0 || fc[2][0] < 0 ||
            fc[3][0] < 0)
          return kFaceMatch;
        oct[i] = oct[j];
        oct[i][ax] ^= 1;
        for (int q = 0; q < 4; ++q) {
          const int k = ref::kFace[lf][q];
          Coord c = fc[q];
          c[ax] = oct[i][ax] == 0 ? 0 : 2;
          if (!put(lat, c, m.corners(d)[partner(k, lf / 2)])) return kFaceMatch;
        }
        for (int e = 0; e < i; ++e)
          if (placed[e] && oct[e] == oct[i]) return kFaceMatch;
        placed[i] = progress = true;
      }
    }
    if (!progress) break;
  }
  for (int i = 0; i < n; ++i)
    if (!placed[i]) return kFaceMatch;
  for (int a = 0; a < 3; ++a) {
    lo[a] = 0;
    hi[a] = 2;
  }
  if (n == 4) {  // thin along the edge (v, w): c0's own span
    const Coord cw = coord_of(lat, w);
    for (int a = 0; a < 3; ++a)
      if (cw[a] != 1) {
        lo[a] = std::min(1, cw[a]);
        hi[a] = std::max(1, cw[a]);
      }
  }
  return kNone;
}

// The parent's outer faces: each made of 4 (or 2) faces of the block's
// cells, all boundary or all interior (else the 26-node element cannot
// represent it).
Stage Coarsener::Impl::block_faces(const Plan& p,
                                   const std::array<NodeId, 27>& lat,
                                   const Coord& lo, const Coord& hi) {
  std::array<int, 6> bnd;
  bnd.fill(-1);
  for (int i = 0; i < p.n_members; ++i) {
    const CellId d = p.members[i];
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(d, lf);
      const HalfFaceId o = m.opposite(h);
      if (o.is_valid() && !m.is_master(h) && !m.is_slave(h) &&
          p.member(cell_of(o)))
        continue;  // inside the block
      std::array<Coord, 4> fc{};
      for (int q = 0; q < 4; ++q)
        fc[q] = coord_of(lat, m.corners(d)[ref::kFace[lf][q]]);
      int f = -1;
      for (int a = 0; a < 3; ++a) {
        const int val = fc[0][a];
        if (fc[1][a] != val || fc[2][a] != val || fc[3][a] != val) continue;
        if (val == lo[a]) f = 2 * a;
        if (val == hi[a]) f = 2 * a + 1;
      }
      if (f < 0) return kFaceMatch;
      const int b = m.is_boundary(h) ? 1 : 0;
      if (bnd[f] >= 0 && bnd[f] != b) return kBoundaryMismatch;
      bnd[f] = b;
    }
  }
  return kNone;
}

// No staggered edges (as for a pair, plan.cpp): a parent edge (x, y) with
// midedge s must not overlap another element's edge (s, z) whose midedge
// is x or y.
Stage Coarsener::Impl::block_staggered_edges(const Plan& p) {
  for (int e = 0; e < 12; ++e) {
    const NodeId s = p.extra[e];
    if (!s.is_valid()) continue;
    const NodeId x = p.corners[ref::kEdge[e][0]],
                 y = p.corners[ref::kEdge[e][1]];
    for (CellId d : m.cells_of(s)) {
      if (p.member(d) || !m.is_transition(d)) continue;
      const int ks = local_index(m.corners(d), s);
      if (ks < 0) continue;
      for (int ed = 0; ed < 12; ++ed) {
        if (ref::kEdge[ed][0] != ks && ref::kEdge[ed][1] != ks) continue;
        const NodeId mid = m.slot(d, 8 + ed);
        if (mid.is_valid() && (mid == x || mid == y)) return kGrading;
      }
    }
  }
  return kNone;
}

// 4.7.5 for a block: a cell of the block with no free face must not touch
// the surface (the dimple of an interior element merged with surface
// ones); moved surface nodes stay on their exact plane.
Stage Coarsener::Impl::block_dimple(const Plan& p) {
  for (int i = 0; i < p.n_members; ++i) {
    const CellId d = p.members[i];
    if (free_face_count(d) > 0) continue;
    for (NodeId u : m.corners(d))
      if (surf.on_surface(u)) return kDimple;
  }
  for (const auto& [u, target] : p.moves)
    if (surf.on_surface(u) && !on_plane_of_star(u, target))
      return kBoundaryPlane;
  return kNone;
}

// The block of n cells around v (8: all of v's cells; 4: those around v's
// edge to w) as the plan of one parent, with the checks that need no edit.
Stage Coarsener::Impl::plan_block(NodeId v, NodeId w, int n, Plan& p) {
  p.shared.clear();
  p.moves.clear();
  p.n_members = n;
  int k = 0;
  for (CellId d : m.cells_of(v))
    // the cells v is a corner of (not those it hangs in)
    if (local_index(m.corners(d), v) >= 0 &&
        (n == 8 || local_index(m.corners(d), w) >= 0)) {
      if (k == n) return kFaceMatch;
      p.members[k++] = d;
    }
  if (k != n) return kFaceMatch;
  std::sort(p.members.begin(), p.members.begin() + n);
  p.a = p.members[0];
  p.b = p.members[1];
  for (int i = 0; i < n; ++i) {
    const CellId d = p.members[i];
    if (opt.pair_filter && i > 0 && !opt.pair_filter(p.a, d)) return kFiltered;
    if (edge_element(d)) return kElementEdge;
    if (m.material(d) != m.material(p.a)) return kMaterial;
    if (generation(d) != generation(p.a)) return kGeneration;
    // a cell with hanging nodes would leave two levels on the parent's edges
    if (m.is_transition(d)) return kBinaryGrading;
  }
  std::array<NodeId, 27> lat{};
  Coord lo{}, hi{};
  if (const Stage s = place_block(v, w, n, p, lat, lo, hi); s != kNone)
    return s;
  for (int c = 0; c < 8; ++c) p.corners[c] = lat[at(slot_coord(c, lo, hi))];
  for (int s = 8; s < 26; ++s) {
    const Coord c = slot_coord(s, lo, hi);
    p.extra[s - 8] = c[0] < 0 || c[1] < 0 || c[2] < 0 ? NodeId() : lat[at(c)];
    if (p.extra[s - 8].is_valid()) p.shared.push_back(p.extra[s - 8]);
  }
  p.centre = n == 8 ? v : NodeId();
  if (const Stage s = block_faces(p, lat, lo, hi); s != kNone) return s;
  if (const Stage s = block_staggered_edges(p); s != kNone) return s;
  if (opt.shift)
    for (int s = 8; s < 26; ++s) {
      const NodeId u = p.extra[s - 8];
      if (!u.is_valid()) continue;
      const Point x = slot_position(m, p.corners, s);
      if (x != m.point(u)) p.moves.emplace_back(u, x);
    }
  return kNone;
}

// The blocks of n cells around v into plans_[0, k): the 2x2x2 block (n = 8)
// or the 2x2 blocks around each of v's edges (n = 4).
std::size_t Coarsener::Impl::block_candidates(NodeId v, int n, Refusal& why) {
  std::size_t k = 0;
  bool any = false;
  auto consider = [&](NodeId w) {
    any = true;
    if (k == plans_.size()) plans_.emplace_back();
    Plan& p = plans_[k];
    p.parent_sj = p.estimate = 0;
    Stage s = plan_block(v, w, n, p);
    if (s == kNone) s = judge_parent(p);
    if (s == kNone) s = block_dimple(p);
    if (s == kFiltered) return;  // not a candidate: no refusal
    if (s != kNone) {
      why.note(s, p.a, p.b);
      return;
    }
    ++k;
  };
  const auto cells = m.cells_of(v);
  if (n == 8) {
    if (cells.size() == 8) consider(NodeId());
    if (!any) why.note(kNoBlock, CellId(), CellId());
    return k;
  }
  // v's edge neighbours w with exactly 4 cells around the edge (v, w):
  // each cell counts its 3 edges at v
  ring_.clear();
  edge_count_.clear();
  for (CellId d : cells) {
    const int kv = local_index(m.corners(d), v);
    if (kv < 0) continue;  // v hangs in d (a slot node, no corner)
    for (int ax = 0; ax < 3; ++ax) {
      const NodeId w = m.corners(d)[partner(kv, ax)];
      if (ring_.insert(w)) edge_count_.push_back(0);
      ++edge_count_[ring_.index_of(w)];
    }
  }
  for (std::size_t i = 0; i < ring_.size(); ++i)
    if (edge_count_[i] == 4) consider(ring_.items()[i]);
  if (!any) why.note(kNoBlock, CellId(), CellId());
  return k;
}

}  // namespace tthex
