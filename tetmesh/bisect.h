// tthex -- longest-edge bisection of the tets above a volume bound.
//
// TetGen meets -a during refinement, but its optimisation (-O: flips and
// vertex smoothing) then grows a few tets past it: on the fandisk at
// -a2e-6, 252 of 481,411 tets, by up to 42 %. Meshing again under a smaller
// bound costs a whole TetGen run per try and refines everywhere (three
// tries there: 25.0 s instead of 8.1, 17 % more tets); splitting just those
// tets takes 0.15 s and adds 1,069 tets.
#pragma once

#include "core/tet_mesh.h"

#include <cstddef>

namespace tthex {

struct BisectOptions {
  //! Every tet must end with a volume at most this (> 0).
  double max_volume = 0;
  //! Passes at most (>= 1); each halves the tets it splits, so a tet k
  //! times over the bound needs about log2(k) of them.
  int max_passes = 16;
};

struct BisectStats {
  std::size_t over = 0;   //!< tets over the bound before the first pass
  std::size_t edges = 0;  //!< edges split
  std::size_t added = 0;  //!< tets added
  int passes = 0;
  bool met = false;  //!< no tet left over the bound
};

//! Splits the longest edge of every tet over opt.max_volume at its
//! midpoint, together with every tet around that edge (so the mesh stays
//! conforming), until none is over or max_passes. The edges of one pass
//! share no tet. A boundary edge's midpoint lies on the boundary, because the
//! edge does. Orientation and materials are kept; existing node and tet ids
//! keep their meaning (new nodes and tets are appended). Deterministic.
BisectStats bisect_oversized(TetMesh& m, const BisectOptions& opt);

}  // namespace tthex
