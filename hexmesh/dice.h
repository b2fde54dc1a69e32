// tthex -- TTH dicing: every tet into 4 hexes (thesis 3.1.1).
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

#include <string_view>

namespace tthex {

//! Where dicing puts each tet's centroid node (thesis 3.1.1, footnote 5).
enum class CentroidPlacement {
  //! At the tet's centre of volume (the mean of its 4 vertices).
  volume,
  //! Started at the centre of volume and moved, with the tet's vertices,
  //! midedge and midface nodes fixed, to raise the smallest Verdict scaled
  //! Jacobian of the corner terms that the centroid enters (corners 2, 5, 6,
  //! 7 and the centre term of each of the tet's 4 hexes). Kept only if the
  //! node stays strictly inside the tet (exact predicate), no hex has
  //! det J <= 0 at its centroid or a Gauss point, and the smallest scaled
  //! Jacobian of the 4 hexes is not lower than with `volume`; otherwise the
  //! centre of volume is used. Deterministic, tet by tet.
  shape,
};

struct DiceOptions {
  //! Build node->cell incidence and half-face adjacency of the result
  //! (needed by checks, smoothing and coarsening; costs memory and time).
  bool build_adjacency = true;
  //! Where each tet's centroid node goes. Default: volume.
  CentroidPlacement centroid = CentroidPlacement::volume;
};

//! "volume" or "shape".
const char* to_string(CentroidPlacement p);
//! Parses "volume" or "shape".
//! \throw InvalidInput naming the value and the valid ones otherwise
CentroidPlacement parse_centroid_placement(std::string_view name);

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
//! carrying the tet's material. With CentroidPlacement::volume each diced hex
//! is convex with planar faces; with `shape` the 3 faces through the centroid
//! are in general bilinear (not planar), shared exactly by the neighbouring
//! hex of the same tet, and the 4 hexes still fill the tet exactly.
//! \throw InvalidInput when a tet is inverted or flat (exact predicate) or
//! names a missing node
HexMesh dice(const TetMesh& tets, const DiceOptions& opt = {},
             DiceStats* stats = nullptr);

}  // namespace tthex
