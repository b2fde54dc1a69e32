// tthex -- geometry of the 8- to 26-node linear transition hexahedron
// (docs/transition-element.md, in core/reference_hex.h's numbering): the
// element is piecewise trilinear on the 8 octants of its 3x3x3 lattice.
#pragma once

#include "core/hex_mesh.h"

#include <array>
#include <cstdint>
#include <set>
#include <unordered_map>
#include <vector>

namespace tthex {

//! Lattice index of (i,j,k) in {0,1,2}^3 (i along r).
constexpr int lattice_index(int i, int j, int k) { return (k * 3 + j) * 3 + i; }

//! Positions of the 27 lattice points of cell c: present nodes where they
//! are, absent ones interpolated by the element's own (hierarchical) map:
//! x = sum B_corner x_c + sum_present-edges B_e d_e + sum_present-faces B_f
//! d_f, with surpluses d_e = x_e - (x_a + x_b)/2 and d_f = x_f - (average of
//! the face corners) - 1/2 sum_{present e in f} d_e.
std::array<Point, 27> transition_lattice(const HexMesh& m, CellId c);

//! The 8 octant sub-hexes (reference_hex corner order) of cell c.
std::array<HexPoints, 8> transition_octants(const HexMesh& m, CellId c);

//! min det J over the centroid and Gauss points of every octant of c
//! (the corner hex itself when c has no optional node).
double transition_min_detj(const HexMesh& m, CellId c);

// ---- hanging nodes: the one rule ------------------------------------------
//
// A node in an optional slot of an element hangs from that slot's parents,
// the ends of its edge (slots 8-19) or the corners of its face (20-25), and
// sits at their average: the edge's midpoint, the face's centre. There it
// lies on the corners' trilinear geometry, so the element's shape is its
// corners' shape (every surplus of transition_lattice() is 0), and a finer
// neighbour with that node as a corner meets the element conformingly.

//! The parents of one optional slot, in slot order (kEdge / kFace), and
//! each one's weight in the hanging node's position (1/2 or 1/4).
struct SlotParents {
  std::array<NodeId, 4> node{};
  int count = 0;  //!< 2 (midedge) or 4 (midface)
  [[nodiscard]] double weight() const { return count == 2 ? 0.5 : 0.25; }
};

//! The parents of optional slot s (8..25) of an element with corners q.
SlotParents slot_parents(const HexCorners& q, int s);

//! Where a node with parents p belongs: 0.5 (a + b), or the sum of 0.25 x_k
//! in slot order (every caller places it with these very operations, so
//! positions agree to the bit).
Point hanging_position(const HexMesh& m, const SlotParents& p);

//! Where the node of optional slot s of an element with corners q belongs.
inline Point slot_position(const HexMesh& m, const HexCorners& q, int s) {
  return hanging_position(m, slot_parents(q, s));
}

//! Every hanging node of a mesh (a node in an optional slot of a live cell)
//! and the one parent set it follows. A node in the slots of several cells
//! has a parent set per cell (as many as differ). Resolved in ascending node
//! order, each node takes the first set, in cell order, whose hanging
//! parents resolve without leading back to a node being resolved. A node
//! whose every set leads back to itself (staggered edges: two coarse edges
//! offset by one fine edge, each one's midedge node the other's end) has no
//! parents: its position is not a function of free nodes.
class HangingNodes {
 public:
  explicit HangingNodes(const HexMesh& m);

  [[nodiscard]] bool hangs(NodeId v) const { return sets_.count(v.idx()) != 0; }
  //! v's parents (v hangs). \throw TopologyError when every parent set of v
  //! leads back to v.
  [[nodiscard]] const SlotParents& parents(NodeId v) const;
  //! The hanging nodes, ascending.
  [[nodiscard]] const std::vector<NodeId>& nodes() const { return nodes_; }

 private:
  std::unordered_map<std::uint32_t, std::vector<SlotParents>> sets_;
  std::unordered_map<std::uint32_t, int> chosen_;  // index into sets_, -1: none
  std::vector<NodeId> nodes_;
  bool resolve(std::uint32_t v, std::set<std::uint32_t>& active);
};

}  // namespace tthex
