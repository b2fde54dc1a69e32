// tthex -- the boundary surface of a hex mesh as an OpenMesh polygon mesh
// that maps back to hex half-faces: one polygon per boundary half-face, its
// corners in outward order with the face's hanging midedge nodes inserted.
#pragma once

#include "core/hex_mesh.h"

#include <memory>
#include <vector>

namespace tthex {

class BoundarySurface {
 public:
  //! Builds the surface from every boundary half-face of m.
  //! \throw TopologyError when it is not manifold, InvalidInput without
  //! adjacency (require_adjacency())
  explicit BoundarySurface(const HexMesh& m);
  ~BoundarySurface();
  BoundarySurface(BoundarySurface&&) noexcept;
  BoundarySurface& operator=(BoundarySurface&&) noexcept;

  //! Re-syncs the polygons of the given cells' faces (live or removed) with
  //! m after a local edit. Returns false when the result is not a manifold
  //! polygon mesh (the caller rolls back and calls update() again).
  bool update(const HexMesh& m, const std::vector<CellId>& cells);

  //! True when node v lies on the boundary (belongs to a boundary polygon).
  [[nodiscard]] bool on_surface(NodeId v) const;
  //! Boundary half-faces whose polygon contains v (OpenMesh vertex-face
  //! circulation).
  [[nodiscard]] std::vector<HalfFaceId> faces_at(NodeId v) const;
  //! Boundary half-faces sharing a polygon edge with h.
  [[nodiscard]] std::vector<HalfFaceId> neighbours(HalfFaceId h) const;
  //! Node ids of h's polygon, in outward order.
  [[nodiscard]] std::vector<NodeId> polygon(HalfFaceId h) const;
  [[nodiscard]] bool has_face(HalfFaceId h) const;
  [[nodiscard]] std::size_t num_faces() const;
  //! Total area (each polygon fan-triangulated from the mesh positions).
  [[nodiscard]] double area(const HexMesh& m) const;
  //! Whether the OpenMesh surface is closed (no border halfedge).
  [[nodiscard]] bool is_closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Unit normal of face h of the hex mesh from its diagonals (V13 x V24, the
//! thesis's Figure 4.2), pointing out of the cell.
Point face_normal(const HexMesh& m, HalfFaceId h);

}  // namespace tthex
