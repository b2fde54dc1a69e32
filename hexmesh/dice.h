// tthex -- TTH dicing: every tet into 4 hexes (thesis 3.1.1).
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

namespace tthex {

struct DiceOptions {
  //! Build node->cell incidence and half-face adjacency of the result
  //! (needed by checks, smoothing and coarsening; costs memory and time).
  bool build_adjacency = true;
};

//! Counts of what dicing created.
struct DiceStats {
  std::size_t tet_nodes = 0, edges = 0, faces = 0, tets = 0;
};

//! Dices each tet (a,b,c,d) into 4 hexes, one per tet vertex: the vertex,
//! its 3 midedge nodes, its 3 midface nodes and the centroid, with midedge
//! and midface nodes shared between neighbouring tets.
//!
//! Node ids: the tet mesh's nodes keep their ids 0..V-1; then the E midedge,
//! F midface and T centroid nodes follow (nodes = V + E + F + T). Hex
//! 4t+i belongs to tet t's vertex i, in reference_hex order
//! (vertex, m_ab, f_abc, m_ac, m_ad, f_abd, centroid, f_acd for the even
//! permutation (a,b,c,d) that starts at that vertex), positively oriented and
//! carrying the tet's material. Each diced hex is convex with planar faces.
//! \throw InvalidInput when a tet is inverted or flat (exact predicate) or
//! names a missing node
HexMesh dice(const TetMesh& tets, const DiceOptions& opt = {},
             DiceStats* stats = nullptr);

}  // namespace tthex
