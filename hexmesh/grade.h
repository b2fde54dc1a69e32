// tthex -- grading a diced mesh from its size zones: the hexes counted per
// zone, and h-coarsening of the coarse zone (the cells outside every fine
// zone) while the fine zones stay as the tet stage made them.
#pragma once

#include "core/hex_mesh.h"
#include "hexmesh/coarsen/driver.h"
#include "tetmesh/tetrahedralize.h"

#include <cstddef>

namespace tthex {

//! Hexes whose corner average lies in a fine zone (SizeZone::contains of
//! any zone), and the rest.
struct ZoneHexes {
  std::size_t fine = 0, rest = 0;
};

ZoneHexes count_zone_hexes(const HexMesh& m, const std::vector<SizeZone>& z);

struct GradeOptions {
  //! The zones, the growth and the far size of the tet stage.
  TetOptions sizing;
  //! The coarse zone's hexes after / before, in (0, 1): the goal.
  double coarsen_ratio = 0.5;
  //! The quality floor of every merge (CoarsenOptions::min_scaled_jacobian;
  //! its default keeps the worse of 0.2 and the mesh's own minimum).
  double min_scaled_jacobian = CoarsenOptions::kKeepMeshFloor;
  //! Passes at most; the goal, the floor or no progress end the run first.
  long passes = 1000;
  //! The fine zones are kept: a node is tried only when no corner of a hex
  //! around it lies in a zone (SizeZone::contains), so a hex with a corner
  //! in a zone is never merged (box and sphere zones are also
  //! CoarsenRunOptions::keep; a near: zone's band is not a box).
};

struct GradeReport {
  //! By corner average; a merge's shift can move a neighbour's centre
  //! across a zone's edge, so `after.fine` may differ from `before.fine`
  //! by a few even though no fine hex merged.
  ZoneHexes before, after;
  //! The fine hexes before that are still there with the same corners.
  std::size_t fine_kept = 0;
  std::size_t nodes_tried = 0;
  CoarsenRun run;
};

//! Coarsens m outside its fine zones towards opt.coarsen_ratio.
//! \throw InvalidInput for a ratio outside (0, 1) or no zone
GradeReport coarsen_coarse_zone(HexMesh& m, const GradeOptions& opt);

}  // namespace tthex
