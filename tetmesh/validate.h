// tthex -- validation and repair of a tet mesh read from another tool.
//
// check_tet_mesh() reports; repair_tet_mesh() fixes what can be fixed without
// changing the domain and refuses the rest:
//  - inverted tets (exact orient3d < 0): flipped;
//  - zero-volume tets (exactly coplanar corners, or a repeated corner) and
//    slivers (normalized volume below a threshold): removed when that opens
//    no hole (one side of the flat tet lies on the boundary, or a repeated
//    corner glues its two neighbours together), else refused;
//  - duplicate nodes (closer than a tolerance relative to the bounding box
//    diagonal): merged; unused nodes: dropped;
//  - faces shared by more than two tets, non-manifold vertices or edges,
//    disconnected meshes, non-finite coordinates, corners naming missing
//    nodes: refused.
#pragma once

#include "core/tet_mesh.h"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tthex {

struct TetCheckOptions {
  //! A tet is a sliver when 6 sqrt(2) |V| / l_rms^3 (1 for a regular tet,
  //! l_rms = root mean square edge length) is below this, and V != 0.
  //! 1e-6: TetGen's own -q2 meshes reach 3e-6 (double-torus sample), and
  //! their hexes are valid; below 1e-6 a tet is flat for every purpose.
  double sliver_threshold = 1e-6;
  //! Nodes closer than this times the bounding-box diagonal are duplicates.
  double merge_tolerance = 1e-10;
  //! repair_tet_mesh(): slivers it cannot remove without a hole stay, not
  //! an error (their nodes are inside the solid, where smoothing moves
  //! them); zero-volume tets are always an error.
  bool keep_slivers = false;
  //! File ids for messages (TetFile::tet_ids / node_ids); when null, the
  //! position in file order counted from 1.
  const std::vector<std::int64_t>* tet_ids = nullptr;
  const std::vector<std::int64_t>* node_ids = nullptr;
};

//! Everything check_tet_mesh() found; ids are TetMesh indices.
struct TetProblems {
  std::vector<TetId> bad_corner;   //!< corner names no node
  std::vector<NodeId> non_finite;  //!< NaN or inf coordinates
  std::vector<TetId> inverted;     //!< orient3d < 0
  std::vector<TetId> zero_volume;  //!< orient3d == 0 or a repeated corner
  std::vector<TetId> slivers;      //!< tiny normalized volume, not zero
  //! Node pairs within the merge tolerance (later node, earlier node).
  std::vector<std::pair<NodeId, NodeId>> duplicate_nodes;
  std::vector<NodeId> unused_nodes;
  //! Faces in more than two tets: the face's nodes (sorted).
  std::vector<std::array<NodeId, 3>> overshared_faces;
  std::vector<NodeId> nonmanifold_nodes;  //!< tets around form > 1 fan
  std::vector<std::array<NodeId, 2>> nonmanifold_edges;
  std::size_t components = 0;  //!< face-connected parts (0 when no tets)
  std::size_t boundary_faces = 0, interior_faces = 0;
  double min_normalized_volume = 0;  //!< over tets with distinct corners

  //! No problem at all.
  [[nodiscard]] bool ok() const;
  //! Problems repair_tet_mesh() can never fix.
  [[nodiscard]] bool unrepairable() const;
  //! One line: "3 inverted tets (ids 4, 9, 12), 1 face in more than 2 tets
  //! (nodes 1 2 3), ...", or "ok"; at most max_ids ids per kind.
  [[nodiscard]] std::string describe(const TetCheckOptions& opt = {},
                                     std::size_t max_ids = 8) const;
  //! Why tets that are not ok() are refused: describe(), and, when
  //! repair_tet_mesh() can fix them, that `repair` (the caller's name of
  //! the repair option, "--repair") does.
  [[nodiscard]] std::string refusal(std::string_view repair,
                                    const TetCheckOptions& opt = {}) const;
};

//! \pre nothing: any TetMesh, however broken, is reported on.
TetProblems check_tet_mesh(const TetMesh& m, const TetCheckOptions& opt = {});

//! True when a tet of m has repeated corners, zero volume or a normalized
//! volume under threshold (what check_tet_mesh() reports as zero_volume or
//! slivers), by one pass over the tets: the cheap test before the check.
//! \pre every node id of m valid
bool has_flat_tets(const TetMesh& m, double threshold);

struct TetRepairReport {
  std::size_t flipped = 0;        //!< inverted tets turned positive
  std::size_t merged_nodes = 0;   //!< duplicates merged into an earlier node
  std::size_t dropped_nodes = 0;  //!< unused nodes removed (after merging)
  std::size_t removed_tets = 0;   //!< zero-volume tets and slivers removed
  std::vector<TetId> removed;     //!< their ids in the input mesh
  //! new_to_old_node[i] is the input index of node i of the result.
  std::vector<std::uint32_t> new_to_old_node;
  //! new_to_old_tet[i] is the input index of tet i of the result.
  std::vector<std::uint32_t> new_to_old_tet;
  [[nodiscard]] std::string describe() const;
};

//! Repairs m in place (tet order kept, materials kept) and checks the
//! result. \throw TopologyError naming what is left (ids as in opt), in
//! which case m is unchanged
TetRepairReport repair_tet_mesh(TetMesh& m, const TetCheckOptions& opt = {});

//! Throws unless check_tet_mesh(m).ok(). \throw TopologyError "<name>: ..."
void require_valid_tet_mesh(const TetMesh& m, const std::string& name,
                            const TetCheckOptions& opt = {});

}  // namespace tthex
