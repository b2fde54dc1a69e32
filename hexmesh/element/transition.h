// tthex -- geometry of the 8- to 26-node linear transition hexahedron
// (docs/transition-element.md, in core/reference_hex.h's numbering): the
// element is piecewise trilinear on the 8 octants of its 3x3x3 lattice.
#pragma once

#include "core/hex_mesh.h"

#include <array>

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

}  // namespace tthex
