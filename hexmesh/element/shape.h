// tthex -- shape functions of the 8- to 26-node linear transition hexahedron
// (docs/transition-element.md, in core/reference_hex.h's slot numbering) and
// the sub-cell quadrature it needs.
//
// With B_k(r,s,t) = f(r,c1) f(s,c2) f(t,c3), f(x,0) = 1-|x| (hat) and
// f(x,+-1) = (1+-x)/2, for any subset of the optional slots:
//   N_face = B_face
//   N_edge = B_edge - 1/2 sum_{present faces f containing the edge} N_f
//   N_corner = B_corner - 1/2 sum_{present edges at it} N_e
//                       - 1/4 sum_{present faces at it} N_f
// Absent slots have N = 0. The element is piecewise trilinear on the octants
// of its 3x3x3 lattice; with no optional slot it is the trilinear hex.
#pragma once

#include "core/hex_mesh.h"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace tthex {

//! Bit s set = slot s (reference_hex.h) holds a node. Bits 0-7 (corners) are
//! always set in a legal mask.
using SlotMask = std::uint32_t;
inline constexpr SlotMask kCornerMask = 0xffu;
inline constexpr SlotMask kAllSlotsMask = (1u << 26) - 1;

//! The slots cell c uses.
SlotMask slot_mask(const HexMesh& m, CellId c);

//! Legal = all corners, nothing beyond slot 25, and a midface node only where
//! the 4 midedge nodes of its face are present (2:1 grading, rule C4).
bool is_legal_slot_mask(SlotMask mask);

//! Shape functions and their derivatives d/d(r,s,t) at one point.
struct ShapeValues {
  std::array<double, 26> n{};
  std::array<std::array<double, 3>, 26> dn{};
};

//! N and dN/d(r,s,t) at (r,s,t) in [-1,1]^3. On a kink plane (a coordinate
//! exactly 0) the derivative of a hat is taken from the + side.
//! \pre is_legal_slot_mask(mask) is not required: any subset of the optional
//! slots works (partition of unity and linear completeness hold for all).
void transition_shape(SlotMask mask, double r, double s, double t,
                      ShapeValues& out);

struct QuadPoint {
  double r, s, t, w;
};

//! Directions (bit 0 = r, 1 = s, 2 = t) in which some present optional slot
//! has coordinate 0, i.e. where the shape functions kink.
unsigned kink_directions(SlotMask mask);

//! Sub-cell Gauss rule: each kinked direction is split at 0, then a 2x2x2
//! Gauss rule per sub-cell (8, 16, 32 or 64 points; weights sum to 8). Exact
//! for the trilinear pieces; one 2x2x2 rule over a transition element is not.
std::span<const QuadPoint> transition_quadrature(SlotMask mask);

//! An element ready for integration: its present slots and, per quadrature
//! point, w * det J, N and dN/dx (physical) of the present slots.
struct ElementBasis {
  int n = 0;                      //!< present slots
  std::array<int, 26> slot{};     //!< slot of local function i
  std::array<NodeId, 26> node{};  //!< node of local function i
  struct Point_ {
    double wdet;
    std::array<double, 26> n;
    std::array<std::array<double, 3>, 26> dndx;
  };
  std::vector<Point_> qp;
  double volume = 0;
};

//! Isoparametric basis of cell c (geometry x = sum N_k x_k over the present
//! slots). \throw InvalidInput naming the cell (id + 1) when det J <= 0 at
//! a quadrature point.
ElementBasis element_basis(const HexMesh& m, CellId c);

}  // namespace tthex
