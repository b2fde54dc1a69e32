// tthex -- faces matched on one side only: a hex face that the adjacency
// calls boundary although finer faces of other hexes cover it, because the
// hanging nodes on its edges are not in its slots (a graded mesh whose
// transition elements were lost, or a mesh that was never conforming).
#include "core/hex_mesh.h"
#include "core/reference_hex.h"

#include <algorithm>
#include <span>
#include <unordered_set>

namespace tthex {

namespace {

bool has_corner(const HexCorners& q, NodeId v) {
  return std::find(q.begin(), q.end(), v) != q.end();
}

// The 3 corners that share an edge with corner k.
constexpr auto kCornerNeighbours = [] {
  std::array<std::array<int, 3>, 8> t{};
  std::array<int, 8> n{};
  for (const auto& e : ref::kEdge) {
    t[e[0]][n[e[0]]++] = e[1];
    t[e[1]][n[e[1]]++] = e[0];
  }
  return t;
}();

// The nodes that share an edge of a live hex with v, sorted.
void edge_neighbours(const HexMesh& m, NodeId v, std::vector<NodeId>& out) {
  for (CellId d : m.cells_of(v)) {
    if (!m.is_alive(d)) continue;
    const auto& q = m.corners(d);
    for (int k = 0; k < 8; ++k)
      if (q[k] == v)
        for (int j : kCornerNeighbours[k]) out.push_back(q[j]);
  }
}

// Edge neighbours of the nodes asked for, each gathered once (a boundary
// node is a corner of several boundary faces).
class Neighbours {
 public:
  explicit Neighbours(const HexMesh& m)
      : m_(m), begin_(m.num_node_slots(), kNone), len_(m.num_node_slots(), 0) {}
  //! v's list; valid until the next of() of a node not gathered yet (the
  //! pool may then move).
  std::span<const NodeId> of(NodeId v) {
    if (begin_[v.idx()] == kNone) {
      begin_[v.idx()] = static_cast<std::uint32_t>(pool_.size());
      edge_neighbours(m_, v, pool_);
      std::sort(pool_.begin() + begin_[v.idx()], pool_.end());
      pool_.erase(std::unique(pool_.begin() + begin_[v.idx()], pool_.end()),
                  pool_.end());
      len_[v.idx()] =
          static_cast<std::uint32_t>(pool_.size() - begin_[v.idx()]);
    }
    return {pool_.data() + begin_[v.idx()], len_[v.idx()]};
  }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  const HexMesh& m_;
  std::vector<std::uint32_t> begin_;
  std::vector<std::uint32_t> len_;
  std::vector<NodeId> pool_;
};

// The node that hangs on the edge (a, b) of cell c, from the edge
// neighbours na of a and nb of b: a node that is no corner of c and shares a
// hex edge with a and one with b. Invalid if none.
NodeId hanging_on(const HexCorners& cc, NodeId b, std::span<const NodeId> na,
                  std::span<const NodeId> nb) {
  // the two sorted lists' common nodes
  auto i = na.begin(), j = nb.begin();
  while (i != na.end() && j != nb.end()) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      if (*i != b && !has_corner(cc, *i)) return *i;
      ++i;
      ++j;
    }
  }
  return NodeId();
}

// A boundary half-face of another cell than c with exactly the corners q.
HalfFaceId free_face(const HexMesh& m, const std::array<NodeId, 4>& q,
                     CellId c) {
  const HalfFaceId g = m.find_face(q, c);
  return g.is_valid() && m.is_boundary(g) ? g : HalfFaceId();
}

// The 4th corner x of a boundary face (a, b, x, d) of a cell other than c.
NodeId fourth_corner(const HexMesh& m, CellId c, NodeId a, NodeId b, NodeId d) {
  for (CellId e : m.cells_of(a)) {
    if (e == c || !m.is_alive(e)) continue;
    const auto& q = m.corners(e);
    if (!has_corner(q, b) || !has_corner(q, d)) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const auto f = m.face_corners(e, lf);
      int k = 0;
      while (k < 4 && f[k] != a) ++k;
      if (k == 4) continue;
      // a's two face neighbours are b and d, in either direction
      const NodeId n1 = f[(k + 1) % 4], n3 = f[(k + 3) % 4];
      if ((n1 == b && n3 == d) || (n1 == d && n3 == b)) return f[(k + 2) % 4];
    }
  }
  return NodeId();
}

// The finer boundary faces that cover boundary face lf of c, or none.
std::vector<HalfFaceId> covering_faces(const HexMesh& m, CellId c, int lf,
                                       Neighbours& nb) {
  const auto q = m.face_corners(c, lf);
  const auto& cc = m.corners(c);
  // gather all four first: gathering one may move the pool the others'
  // spans point into; once every list is gathered, of() only reads
  for (int k = 0; k < 4; ++k) (void)nb.of(q[k]);
  std::array<std::span<const NodeId>, 4> nbr;
  for (int k = 0; k < 4; ++k) nbr[k] = nb.of(q[k]);
  std::array<NodeId, 4> mid;
  bool any = false;
  for (int k = 0; k < 4; ++k) {
    const NodeId a = q[k], b = q[(k + 1) % 4];
    NodeId s;
    for (int e = 0; e < 12; ++e)
      if ((cc[ref::kEdge[e][0]] == a && cc[ref::kEdge[e][1]] == b) ||
          (cc[ref::kEdge[e][0]] == b && cc[ref::kEdge[e][1]] == a))
        s = m.slot(c, 8 + e);
    mid[k] = s.is_valid() ? s : hanging_on(cc, b, nbr[k], nbr[(k + 1) % 4]);
    any = any || (mid[k].is_valid() && !s.is_valid());
  }
  if (!any) return {};  // nothing hangs on this face's edges
  auto all = [&](std::initializer_list<std::array<NodeId, 4>> faces) {
    std::vector<HalfFaceId> r;
    for (const auto& f : faces) {
      const HalfFaceId g = free_face(m, f, c);
      if (!g.is_valid()) return std::vector<HalfFaceId>();
      r.push_back(g);
    }
    return r;
  };
  if (mid[0].is_valid() && mid[1].is_valid() && mid[2].is_valid() &&
      mid[3].is_valid()) {
    const NodeId f = fourth_corner(m, c, q[0], mid[0], mid[3]);
    if (f.is_valid()) {
      auto r = all({{q[0], mid[0], f, mid[3]},
                    {q[1], mid[1], f, mid[0]},
                    {q[2], mid[2], f, mid[1]},
                    {q[3], mid[3], f, mid[2]}});
      if (!r.empty()) return r;
    }
  }
  if (mid[0].is_valid() && mid[2].is_valid()) {
    auto r = all({{q[0], mid[0], mid[2], q[3]}, {mid[0], q[1], q[2], mid[2]}});
    if (!r.empty()) return r;
  }
  if (mid[1].is_valid() && mid[3].is_valid())
    return all({{q[0], q[1], mid[1], mid[3]}, {mid[3], mid[1], q[2], q[3]}});
  return {};
}

}  // namespace

NonConformity find_nonconforming_faces(const HexMesh& m) {
  NonConformity r;
  if (!m.has_adjacency()) return r;
  std::unordered_set<std::uint32_t> seen;
  Neighbours nb(m);
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      if (!m.is_boundary(h) || seen.count(h.idx())) continue;
      const std::vector<HalfFaceId> fine = covering_faces(m, c, lf, nb);
      if (fine.empty()) continue;
      seen.insert(h.idx());
      for (HalfFaceId g : fine) seen.insert(g.idx());
      ++r.coarse_faces;
      if (r.first.empty())
        r.first = "face " + std::to_string(lf) + " of hex " +
                  std::to_string(ci + 1) + " is covered by " +
                  std::to_string(fine.size()) +
                  " finer faces it is not linked to (their hanging nodes are "
                  "no slots of it)";
    }
  }
  r.faces = seen.size();
  return r;
}

}  // namespace tthex
