// tthex -- selective 2-element h-coarsening of a hex mesh into 8- to 26-node
// transition hexes (thesis chapter 4, rules C1-C6, checks of its Fig. 4.4).
#pragma once

#include "core/hex_mesh.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tthex {

struct CoarsenOptions {
  //! Move hanging nodes to their parent edge's midpoint / face's centre
  //! (thesis eqs 4.1-4.3). false leaves them where they are; the parent then
  //! has the transition element's piecewise geometry.
  bool shift = true;
  //! Merge the legal pair whose worst quality (min scaled Jacobian over the
  //! parent and its neighbours) is best; false = the first legal pair in the
  //! thesis's nested-loop order.
  bool best_pair = true;
  //! Edge-check tolerance between boundary face normals (thesis: 20 deg).
  double edge_angle_deg = 20.0;
  //! Wedge test: adjacent faces within this angle (thesis: 3 deg).
  double wedge_angle_deg = 3.0;
  //! min_scaled_jacobian's default: the worse of kDefaultFloor and the
  //! mesh's own minimum (resolved when the Coarsener is built).
  static constexpr double kKeepMeshFloor = -1;
  static constexpr double kDefaultFloor = 0.2;
  //! Rule C2/C3 beyond the thesis's checks: the parent and every element
  //! whose shape changed must keep a scaled Jacobian above this. 0 forbids
  //! only a negative corner Jacobian (DP <= 0, the thesis's "severely
  //! distorted"); without a floor, near-flat parents pass the thesis's
  //! checks with a scaled Jacobian of 1e-29. The default keeps what the
  //! mesh had: coarsening a smoothed mesh must not undo the smoothing.
  double min_scaled_jacobian = kKeepMeshFloor;
  //! The most cells one merge may take: 8 tries the 2x2x2 block around the
  //! node first, then its 2x2 blocks (4), then pairs (2); 4 starts at the
  //! 2x2 blocks; 2 merges pairs only (the thesis).
  int max_cells = 8;
  //! The fewest: 8 or 4 leave pairs (and 2x2 blocks) out, e.g. for a sweep
  //! of 2x2x2 blocks alone (coarsen_nodes() does, block size by size).
  int min_cells = 2;
  //! Repair smoothing (beyond the thesis, its future work): a merge that
  //! fails its quality floor by less than this fraction of it (its worst
  //! scaled Jacobian in the cells preverification judges is above (1 -
  //! repair_margin) times the floor, and positive) is made, the interior
  //! nodes around it are smoothed (LocalSmoother: the corners of the parent
  //! and of every cell the merge reshaped; boundary and hanging nodes
  //! stay), and it is judged again with everything the smoothing changed;
  //! it is rolled back exactly when it still fails. A wedge (scaled
  //! Jacobian <= 0) is no near miss: on diced meshes its flat corner is a
  //! hanging node held at its parents' midpoint, and of 12,458 such repairs
  //! on platen fine 20 merged. 0: no repair (the mesh is the same as before
  //! repairs existed, bit for bit).
  double repair_margin = 0.5;
  //! The repair's sweeps over the nodes (SmoothOptions::iterations).
  int repair_sweeps = 4;
  //! Near misses repaired per attempt at most, the best first.
  int repair_candidates = 1;
  //! When set, only pairs (a, b) for which it returns true may merge (the
  //! others are not candidates: they leave no refusal). For tools that
  //! restrict merging to chosen elements, and for tests.
  std::function<bool(CellId, CellId)> pair_filter = nullptr;
};

//! The outcome of one attempt at a node: a merge of 2 cells (a pair
//! sharing a face), 4 (a 2x2 block around an edge) or 8 (the 2x2x2 block
//! around the node), or a refusal.
struct CoarsenAttempt {
  NodeId node;
  bool merged = false;
  //! For a refusal: the check that refused ("edge-check: ...",
  //! "element-edge", "material", "generation", "face-match", "binary-grading",
  //! "dimple", "boundary-plane", "grading", "verification: inverted",
  //! "verification: wedge", "verification: distorted", "no-pair"; in a
  //! sweep of blocks alone, "no-block": the node has no 2x2x2 or 2x2 block
  //! of hexes), the furthest any pair or block got.
  std::string rule;
  CellId a, b;  //!< the merged (or last refused) pair; a is the parent
  //! A merge's cells, the parent first (2, 4 or 8 of them).
  std::array<CellId, 8> cells{};
  int n_cells = 0;
  double parent_scaled_jacobian = 0;
  double min_scaled_jacobian = 0;  //!< over the parent and its neighbours
  int pairs_tried = 0;
  int repairs_tried = 0;      //!< near misses smoothed and judged again
  bool repaired = false;      //!< the merge passed after a repair
  double repair_seconds = 0;  //!< spent in the repairs (merge to rollback)
  //! The last repair's worst scaled Jacobian (parent and reshaped cells)
  //! merged, before smoothing and after (-2: it got no further).
  double repair_before = -2, repair_after = -2;
};

//! Coarsens a hex mesh in place, one node at a time. Keeps the adjacency,
//! incidence and boundary surface up to date locally: the cost of an attempt
//! does not grow with the mesh.
class Coarsener {
 public:
  //! Builds adjacency when missing and the boundary surface.
  //! \throw TopologyError when the mesh's boundary is not manifold
  Coarsener(HexMesh& m, const CoarsenOptions& opt = {});
  ~Coarsener();

  //! Tries to merge hexes around node v: its 2x2x2 block, a 2x2 block
  //! around one of its edges, or a pair sharing a face (largest first,
  //! within CoarsenOptions::min_cells..max_cells).
  CoarsenAttempt coarsen_at(NodeId v);
  //! Changes CoarsenOptions::min_cells and max_cells.
  void set_cell_range(int min_cells, int max_cells);

  [[nodiscard]] const HexMesh& mesh() const { return m_; }
  //! The quality floor in use (CoarsenOptions::min_scaled_jacobian, the
  //! default resolved).
  [[nodiscard]] double min_scaled_jacobian() const;
  //! Area of the boundary surface (for the C5 invariant).
  [[nodiscard]] double boundary_area() const;

 private:
  struct Impl;
  HexMesh& m_;
  std::unique_ptr<Impl> impl_;
};

//! The default quality floor of m: the worse of
//! CoarsenOptions::kDefaultFloor and the lowest scaled Jacobian of m's
//! cells (never below 0).
double default_quality_floor(const HexMesh& m);

//! JSON object (one line) describing an attempt; node and element ids are
//! the file ids (id + 1).
std::string to_json(const CoarsenAttempt& a);

}  // namespace tthex
