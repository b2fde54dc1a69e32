// tthex -- the hexahedral mesh: stable node ids, dense corners, optional
// midedge/midface nodes of 8- to 26-node transition elements, half-face
// adjacency (conforming, boundary, or graded 2/4-way), node -> cell incidence.
#pragma once

#include "core/hex_geometry.h"
#include "core/types.h"

#include <array>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace tthex {

using HexCorners = std::array<NodeId, 8>;

//! A graded face: a coarse (master) half-face that meets 2 or 4 finer
//! (slave) half-faces of neighbouring cells.
struct NcFace {
  std::array<HalfFaceId, 4> slaves{};
  int count = 0;
};

class HexMesh {
 public:
  // ---- nodes --------------------------------------------------------------
  NodeId add_node(const Point& p);
  [[nodiscard]] std::size_t num_node_slots() const { return points_.size(); }
  [[nodiscard]] std::size_t num_nodes() const { return live_nodes_; }
  [[nodiscard]] const Point& point(NodeId v) const { return points_[v.idx()]; }
  void set_point(NodeId v, const Point& p) {
    if (journal_) log_point(v);
    points_[v.idx()] = p;
  }
  [[nodiscard]] bool is_alive(NodeId v) const { return node_alive_[v.idx()]; }
  //! Marks a node dead; it keeps its id slot, dropped when a file is written.
  void remove_node(NodeId v);
  [[nodiscard]] const std::vector<Point>& points() const { return points_; }
  void reserve(std::size_t nodes, std::size_t cells);

  // ---- cells --------------------------------------------------------------
  //! Adds a hex with corners in reference_hex order and a material id.
  CellId add_hex(const HexCorners& c, int material = 0);
  [[nodiscard]] std::size_t num_cell_slots() const { return corners_.size(); }
  [[nodiscard]] std::size_t num_cells() const { return live_cells_; }
  [[nodiscard]] const HexCorners& corners(CellId c) const {
    return corners_[c.idx()];
  }
  void set_corners(CellId c, const HexCorners& v) {
    if (journal_) log_cell(c);
    corners_[c.idx()] = v;
  }
  [[nodiscard]] int material(CellId c) const { return material_[c.idx()]; }
  void set_material(CellId c, int m) {
    if (journal_) log_cell(c);
    material_[c.idx()] = m;
  }
  [[nodiscard]] bool is_alive(CellId c) const { return cell_alive_[c.idx()]; }
  void remove_cell(CellId c);
  [[nodiscard]] HexPoints cell_points(CellId c) const;

  //! Node in slot s (0-25, reference_hex.h) or invalid if the slot is empty.
  [[nodiscard]] NodeId slot(CellId c, int s) const {
    if (s < 8) return corners_[c.idx()][s];
    const std::uint32_t t = transition_[c.idx()];
    return t == kNone ? NodeId() : extra_[t][s - 8];
  }
  //! Sets an optional slot (8-25); an invalid id clears it. A cell whose
  //! optional slots are all empty stops being a transition element.
  void set_slot(CellId c, int s, NodeId v);
  [[nodiscard]] bool is_transition(CellId c) const {
    return transition_[c.idx()] != kNone;
  }
  //! Number of occupied slots (8..26).
  [[nodiscard]] int num_slots_used(CellId c) const;

  // ---- materials ----------------------------------------------------------
  std::map<int, std::string>& material_names() { return material_names_; }
  [[nodiscard]] const std::map<int, std::string>& material_names() const {
    return material_names_;
  }

  // ---- adjacency ----------------------------------------------------------
  //! Builds node->cell incidence and half-face adjacency from scratch.
  //! \throw TopologyError when a face is shared by more than two cells.
  void build_adjacency();
  [[nodiscard]] bool has_adjacency() const { return !hf_opposite_.empty(); }
  //! Incident cells of a node (corners and optional slots).
  [[nodiscard]] std::span<const CellId> cells_of(NodeId v) const;
  //! The neighbour half-face across h (conforming), or, for the finer side
  //! of a graded face, the coarse master half-face. Invalid on the boundary
  //! and on a master (see nc_face()).
  [[nodiscard]] HalfFaceId opposite(HalfFaceId h) const {
    const HalfFaceId o = hf_opposite_[h.idx()];
    return o.idx() == kMasterMark ? HalfFaceId() : o;
  }
  //! A master's link holds a mark, so these tests need no hash lookup.
  [[nodiscard]] bool is_master(HalfFaceId h) const {
    return hf_opposite_[h.idx()].idx() == kMasterMark;
  }
  [[nodiscard]] bool is_slave(HalfFaceId h) const;
  [[nodiscard]] bool is_boundary(HalfFaceId h) const {
    return !hf_opposite_[h.idx()].is_valid();
  }
  [[nodiscard]] const NcFace* nc_face(HalfFaceId master) const;
  //! Orientation of a conforming link: opposite face corner k equals this
  //! face's corner 0 (bits 0-1); bit 2 is always set for a proper match
  //! (the neighbour runs the other way round).
  [[nodiscard]] std::uint8_t orientation(HalfFaceId h) const {
    return hf_orient_[h.idx()];
  }
  [[nodiscard]] const std::unordered_map<std::uint32_t, NcFace>& nc_faces()
      const {
    return nc_faces_;
  }

  //! Hints the CPU to fetch what cells_of(v) reads (no other effect).
  void prefetch_incidence(NodeId v) const {
    __builtin_prefetch(inc_offset_.data() + v.idx());
    __builtin_prefetch(inc_count_.data() + v.idx());
  }
  //! Hints the CPU to fetch cell c's corners, slots and face links.
  void prefetch_cell(CellId c) const {
    __builtin_prefetch(corners_.data() + c.idx());
    __builtin_prefetch(transition_.data() + c.idx());
    __builtin_prefetch(hf_opposite_.data() + 6 * c.idx());
  }

  // Local updates (used by coarsening; they keep adjacency consistent only
  // when used in matched pairs).
  void link(HalfFaceId a, HalfFaceId b);  //!< conforming pair
  void set_boundary(HalfFaceId h);
  void set_nc(HalfFaceId master, const NcFace& f);
  void clear_nc(HalfFaceId master);
  void add_incident(NodeId v, CellId c);
  void remove_incident(NodeId v, CellId c);
  void replace_incident(NodeId v, CellId from, CellId to);

  // ---- edits that can be undone (a merge and its checks) -------------------
  //! Starts journaling every change; rollback_edit() restores the mesh
  //! exactly (positions, cells, slots, adjacency, incidence). Edits do not
  //! nest. New cells or nodes must not be added while journaling.
  void begin_edit();
  void commit_edit();
  void rollback_edit();
  [[nodiscard]] bool editing() const { return journal_ != nullptr; }

  //! Re-derives the face links of the given cells (live or removed) and of
  //! every face that was linked to them, from their corners and slots
  //! (conforming match first, then 2- and 4-way graded faces). Local: the
  //! cost depends only on the cells' neighbourhood. Journaled.
  void relink_cells(const std::vector<CellId>& cells);

  //! True when face lf of c, a master, has a legal graded pattern: split in
  //! 2 (midedge nodes on one pair of opposite edges, nothing else) or in 4
  //! (all 4 midedge nodes and the midface node). Any other optional node on
  //! a master face makes the coarse side kink where the fine side does not.
  [[nodiscard]] bool legal_master_pattern(CellId c, int lf) const;

  //! Outward-ordered corners of face lf of cell c.
  [[nodiscard]] std::array<NodeId, 4> face_corners(CellId c, int lf) const;
  [[nodiscard]] std::array<NodeId, 4> face_corners(HalfFaceId h) const {
    return face_corners(cell_of(h), local_face(h));
  }
  //! Cell with a face whose corners are exactly q (any order), excluding
  //! `except`; returns the half-face or invalid. Needs incidence.
  [[nodiscard]] HalfFaceId find_face(const std::array<NodeId, 4>& q,
                                     CellId except) const;

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  static constexpr std::uint32_t kMasterMark = 0xfffffffeu;
  using Extra = std::array<NodeId, 18>;  // slots 8..25

  std::vector<Point> points_;
  std::vector<std::uint8_t> node_alive_;
  std::size_t live_nodes_ = 0;

  std::vector<HexCorners> corners_;
  std::vector<int> material_;
  std::vector<std::uint8_t> cell_alive_;
  std::vector<std::uint32_t> transition_;  // index into extra_ or kNone
  std::vector<Extra> extra_;
  std::vector<std::uint32_t> free_extra_;
  std::size_t live_cells_ = 0;
  std::map<int, std::string> material_names_;

  // incidence: CSR with per-node count; lists only shrink in local updates,
  // add_incident uses an overflow map when a list is full.
  std::vector<std::uint32_t> inc_offset_;  // num_nodes+1
  std::vector<std::uint32_t> inc_count_;
  std::vector<CellId> inc_cells_;
  std::unordered_map<std::uint32_t, std::vector<CellId>> inc_overflow_;

  std::vector<HalfFaceId> hf_opposite_;
  std::vector<std::uint8_t> hf_orient_;
  std::unordered_map<std::uint32_t, NcFace> nc_faces_;

  void build_incidence();
  void set_incident_list(NodeId v, std::span<const CellId> list);

  struct Journal;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<Journal> spare_;  // a finished journal, reused
  void log_point(NodeId v);
  void log_node_alive(NodeId v);
  void log_cell(CellId c);
  void log_hf(HalfFaceId h);
  void log_nc(HalfFaceId master);
  void log_incidence(NodeId v);

 public:
  HexMesh();
  ~HexMesh();
  HexMesh(HexMesh&&) noexcept;
  HexMesh& operator=(HexMesh&&) noexcept;
  HexMesh(const HexMesh&);
  HexMesh& operator=(const HexMesh&);

 private:
  void match_graded_faces(std::vector<std::uint8_t>& matched);
  // The ways a transition element's face lf splits into conforming
  // sub-faces when it is graded: 4 quarters (midface node), or 2 halves
  // either way, tried in order.
  struct SubFaces {
    struct Split {
      std::array<std::array<NodeId, 4>, 4> faces;
      int count = 0;
    };
    std::array<Split, 2> splits;
    int count = 0;
  };
  [[nodiscard]] SubFaces sub_faces(CellId c, int lf) const;
};

//! Faces matched on one side only (find_nonconforming_faces()).
struct NonConformity {
  std::size_t coarse_faces = 0;  //!< faces covered by finer faces
  std::size_t faces = 0;         //!< those and the finer faces
  std::string first;             //!< the first one, described (1-based ids)
};

//! Faces that the adjacency calls boundary although 2 or 4 finer boundary
//! faces of other hexes cover them: the nodes hanging on their edges (nodes
//! that share a hex edge with both ends) are not in their slots. A graded
//! mesh whose transition elements were lost looks like that. \pre
//! has_adjacency() (returns nothing otherwise)
NonConformity find_nonconforming_faces(const HexMesh& m);

//! Result of check_topology(): counts and the first problems found.
struct TopologyReport {
  std::size_t cells = 0, nodes = 0;
  std::size_t interior_faces = 0, boundary_faces = 0, graded_faces = 0;
  std::size_t nonreciprocal = 0, inverted = 0, bad_nodes = 0;
  std::size_t unused_nodes = 0;
  std::size_t nonconforming_faces = 0;  //!< NonConformity::faces
  std::vector<std::string> problems;    //!< at most 20 messages
  [[nodiscard]] bool ok() const { return problems.empty(); }
};

//! The one answer of a function that needs the adjacency, takes the mesh
//! const and is given one without it (docs/architecture.md, "Adjacency"; a
//! function taking HexMesh& builds it instead).
//! \throw InvalidInput "<who>: the mesh has no adjacency (call
//! HexMesh::build_adjacency() first)" when !m.has_adjacency()
void require_adjacency(const HexMesh& m, std::string_view who);

//! Consistency checker: valid and alive node ids, no repeated corner, every
//! interior face shared by exactly two hexes, adjacency reciprocal, every
//! element positively oriented (det J > 0 at the centroid and the 8 Gauss
//! points), no face matched on one side only ("non-conforming (N faces)").
//! \throw InvalidInput without adjacency (require_adjacency())
TopologyReport check_topology(const HexMesh& m);

}  // namespace tthex
