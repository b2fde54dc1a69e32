// tthex -- internals shared by the mesh readers and writers (not installed
// API): a text cursor that names file and line in its errors, count guards,
// and the per-format entry points that mesh_io.cpp dispatches to.
#pragma once

#include "core/error.h"
#include "core/text_scan.h"
#include "hexmesh/io/mesh_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace tthex::io {

using text::max_kept_node_id;
using text::TagMap;
using text::TextCursor;
static_assert(TagMap::kNone == MeshContents::kNoPoint);

// ---- transition elements in .vtu and .msh (graded_io.cpp) -----------------

//! The .vtu cell data array of the slot table.
inline constexpr const char* kVtuSlotArray = "tthex_slots";
//! The .msh physical groups of the midedge lines and the midface quads.
inline constexpr const char* kMshMidedgeGroup = "tthex:midedge";
inline constexpr const char* kMshMidfaceGroup = "tthex:midface";

//! True when a live cell of m is a transition element.
bool has_transitions(const HexMesh& m);

//! The writers' uniform view of the two mesh kinds (.msh, .vtu): slots,
//! liveness, corners, materials and, for hexes, the transition slots. Each
//! writer adds its own element type code (kType).
template <class Mesh>
struct MeshAccess;

template <>
struct MeshAccess<HexMesh> {
  const HexMesh& m;
  static constexpr int kNodes = 8;
  [[nodiscard]] std::size_t node_slots() const { return m.num_node_slots(); }
  [[nodiscard]] bool node_alive(std::size_t v) const {
    return m.is_alive(NodeId(v));
  }
  [[nodiscard]] std::size_t cell_slots() const { return m.num_cell_slots(); }
  [[nodiscard]] bool cell_alive(std::size_t c) const {
    return m.is_alive(CellId(c));
  }
  [[nodiscard]] int material(std::size_t c) const {
    return m.material(CellId(c));
  }
  [[nodiscard]] const HexCorners& corners(std::size_t c) const {
    return m.corners(CellId(c));
  }
  [[nodiscard]] const Point& point(std::size_t v) const {
    return m.point(NodeId(v));
  }
  [[nodiscard]] std::size_t live_cells() const { return m.num_cells(); }
  [[nodiscard]] std::size_t live_nodes() const { return m.num_nodes(); }
  [[nodiscard]] bool graded() const { return has_transitions(m); }
  [[nodiscard]] bool is_transition(std::size_t c) const {
    return m.is_transition(CellId(c));
  }
  [[nodiscard]] NodeId slot(std::size_t c, int s) const {
    return m.slot(CellId(c), s);
  }
};

template <>
struct MeshAccess<TetMesh> {
  const TetMesh& m;
  static constexpr int kNodes = 4;
  [[nodiscard]] std::size_t node_slots() const { return m.num_nodes(); }
  [[nodiscard]] bool node_alive(std::size_t) const { return true; }
  [[nodiscard]] std::size_t cell_slots() const { return m.num_tets(); }
  [[nodiscard]] bool cell_alive(std::size_t) const { return true; }
  [[nodiscard]] int material(std::size_t c) const {
    return m.material(TetId(c));
  }
  [[nodiscard]] const TetCorners& corners(std::size_t c) const {
    return m.tet(TetId(c));
  }
  [[nodiscard]] const Point& point(std::size_t v) const {
    return m.point(NodeId(v));
  }
  [[nodiscard]] std::size_t live_cells() const { return m.num_tets(); }
  [[nodiscard]] std::size_t live_nodes() const { return m.num_nodes(); }
  [[nodiscard]] bool graded() const { return false; }
  [[nodiscard]] bool is_transition(std::size_t) const { return false; }
  [[nodiscard]] NodeId slot(std::size_t, int) const { return NodeId(); }
};
//! Why the optional slots e (point indices, kNoPoint = empty) of a hex with
//! corners q cannot be, or "" when they can: a slot holds a corner, or two
//! slots hold the same node.
std::string check_slot_row(const std::array<std::uint32_t, 8>& q,
                           const std::array<std::uint32_t, 18>& e);

//! A graded mesh as gmsh elements: a 3-node line (ends, midedge node) per
//! split edge, a 9-node quad (corners, midedge nodes of its edges 0-1 1-2
//! 2-3 3-0, midface node) per split face.
struct GradedElements {
  std::vector<std::array<NodeId, 3>> lines;
  std::vector<std::array<NodeId, 9>> quads;
};
//! Fills out; returns "" or why m's slots cannot be written that way (the
//! hexes on an edge or face disagree on its slot node, or a midface node
//! lacks its face's midedge nodes).
std::string graded_elements(const HexMesh& m, GradedElements& out);

//! The lines and quads as read (point indices) with the file position of
//! each, for errors.
struct GradedLine {
  std::array<std::uint32_t, 3> nodes;
  std::size_t pos;
};
struct GradedQuad {
  std::array<std::uint32_t, 9> nodes;
  std::size_t pos;
};
//! Sets c.extra from the lines and quads: a hex edge with a line gets its
//! midedge node, a hex face with a quad its midface node. Calls fail(pos,
//! what), which must throw, for a line or quad on no hex, two on one edge
//! or face, or a slot row that check_slot_row() refuses.
void slots_from_graded(
    MeshContents& c, const std::vector<GradedLine>& lines,
    const std::vector<GradedQuad>& quads,
    const std::function<void(std::size_t, const std::string&)>& fail);

// ---- solver decks read back (deck_io.cpp) ----------------------------------

//! Rebuilds in c the graded mesh that a deck of tthex export describes (f:
//! its equations and TTHEX PARENTS table; c: its points, hexes with node ids
//! = label - 1): the constraints export's hanging nodes become the slots of
//! the hexes they hang on, the exact export's 8 sub-hexes per transition
//! element become that element. Then the deck must be exactly what tthex
//! export writes for the rebuilt mesh. A deck without ties or table is left
//! alone. \throw InvalidInput naming file (and line) otherwise
void graded_from_deck(MeshContents& c, const TetFile& f,
                      const std::string& path);
//! The HexMesh of c (mesh_io.cpp's conversion: the file's node ids kept).
HexMesh hex_mesh_of(const MeshContents& c);

// per-format entry points
MeshContents read_msh(const std::string& path, std::string_view text);
MeshContents read_vtu(const std::string& path, std::string_view text);
MeshContents read_tth(const std::string& path, std::string_view text);
void write_msh_tets(const TetMesh& m, const std::string& path);
void write_vtu_tets(const TetMesh& m, const std::string& path, bool ascii);

}  // namespace tthex::io
