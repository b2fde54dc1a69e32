// tthex view -- what the page draws, taken from a hex mesh: the boundary
// faces, the faces a crinkle clip exposes, and the node facts the page shows
// on selection. Read-only over HexMesh's public API.
#pragma once

#include "core/hex_mesh.h"
#include "view/blob.h"

#include <cstdint>
#include <vector>

namespace tthex::view {

inline constexpr std::uint32_t kNoRow = 0xffffffffu;

//! Row of every cell slot: the live cell's position in id order (the row of
//! compute_quality(), and the element id a written file gives it, minus 1);
//! kNoRow for removed cells.
std::vector<std::uint32_t> cell_rows(const HexMesh& m);

//! Axis-aligned bounds of the live nodes.
struct Bounds {
  Point lo = Point::Zero(), hi = Point::Zero();
};
Bounds bounds(const HexMesh& m);

//! The boundary surface: arrays node_ids (file ids), positions (3 per node,
//! relative to `origin`, float), quads (4 indices into node_ids per face,
//! outward), face_row (the cell's row) and face_cell_min (the cell's smallest
//! x, y, z, relative to origin: the page hides a face whose cell a clip
//! removes). Meta: faces, nodes, origin. \pre m.has_adjacency()
Blob boundary_blob(const HexMesh& m, const std::vector<std::uint32_t>& rows,
                   const Point& origin);

//! The crinkle clip at coordinate `offset` along `axis` (0, 1, 2): a cell is
//! kept when its smallest coordinate is below offset, and "cut" when it is
//! kept and reaches offset. The blob holds the faces of cut cells whose
//! neighbour is removed (same arrays as boundary_blob but face_cell_min);
//! meta: faces, nodes, cut_cells, kept_cells. \pre m.has_adjacency()
//! face_rows, when given, receives the rows of the faces' cells too.
Blob cut_blob(const HexMesh& m, const std::vector<std::uint32_t>& rows,
              const Point& origin, int axis, double offset,
              std::vector<std::uint32_t>* face_rows = nullptr);

//! The row of each boundary face's cell, in boundary_blob's order.
std::vector<std::uint32_t> boundary_face_rows(
    const HexMesh& m, const std::vector<std::uint32_t>& rows);

//! True when v is a corner, midedge or midface node of a boundary face.
bool on_boundary(const HexMesh& m, NodeId v);

}  // namespace tthex::view
