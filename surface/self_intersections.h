// tthex -- internal: self-intersection search on a triangle soup (the only
// CGAL-including translation unit of tthex::surface).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "surface/surface.h"

namespace tthex::detail {

//! Pairs (i < j) of non-degenerate triangles of s that intersect other than
//! in a shared vertex or a shared edge (CGAL PMP's criterion, applied to the
//! soup so that non-manifold input is handled). Triangles with skip[t] set
//! (degenerate ones) are left out. Exact predicates.
std::vector<std::pair<std::uint32_t, std::uint32_t>> self_intersecting_pairs(
    const TriSurface& s, const std::vector<char>& skip);

}  // namespace tthex::detail
