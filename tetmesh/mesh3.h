// tthex -- the second tetrahedralizer: CGAL Mesh_3 on the solid bounded by a
// closed surface, its sharp edges protected. tetmesh/mesh3_backend.cpp is
// the only file that includes Mesh_3 (it compiles for minutes).
#pragma once

#include "core/tet_mesh.h"
#include "surface/surface.h"
#include "tetmesh/tetrahedralize.h"

#include <cstddef>

namespace tthex {

//! Mesh_3's own criteria (docs/meshing.md maps tthex's options onto them).
//! The sizes come from TetOptions: edge_size (or, without it, the input's
//! mean edge length), max_volume (as the edge of a regular tet of that
//! volume) and the size zones.
struct Mesh3Options {
  //! Edges whose triangles' normals differ by more than this (degrees) are
  //! protected as features (Polyhedral_mesh_domain_with_features_3's
  //! detect_features()).
  double feature_angle_deg = 35;
  //! Largest distance from a boundary facet's circumcentre to the surface
  //! (facet_distance); 0 = 1e-3 of the bounding-box diagonal.
  double facet_distance = 0;
  //! Smallest angle of a boundary facet, degrees (facet_angle; <= 30 for
  //! termination).
  double facet_angle = 25;
  //! Circumradius / shortest edge of a tet (cell_radius_edge_ratio); Mesh_3
  //! terminates only above 2, so TetGen's 1.2 cannot be passed through.
  double radius_edge = 3;
  //! Time limits of the sliver perturber and exuder (they have none by
  //! default), seconds; 0 skips that optimiser.
  double perturb_seconds = 20, exude_seconds = 20;
  //! Refuse (InvalidInput) before meshing when the estimated tet count
  //! (volume / a regular tet of the target edge) exceeds it.
  std::size_t max_tets = 5'000'000;
};

struct Mesh3Report {
  //! input edges protected: creases at the feature angle, found as
  //! detect_features() finds them
  std::size_t feature_edges = 0;
  double edge_size = 0;  //!< the far target edge length used
  double facet_distance = 0;
  double refine_seconds = 0, optimise_seconds = 0;
  double min_dihedral_deg = 0;  //!< of the result
};

//! The far target edge length Mesh_3 meshes s with: sizing.edge_size, or
//! the edge of a regular tet of sizing.max_volume, or else the mean edge
//! length of s's triangles.
double mesh3_edge_size(const TriSurface& s, const TetOptions& sizing);

//! Tetrahedralizes the solid bounded by s with CGAL Mesh_3. The boundary
//! approximates s (within facet_distance of it, its features kept as
//! polylines); it does not keep s's triangles. Every tet positive.
//! \pre s passed require_solid()
//! \throw InvalidInput for bad options, BackendError when CGAL fails or
//! leaves no tet
TetMesh mesh3_tetrahedralize(const TriSurface& s, const TetOptions& sizing,
                             const Mesh3Options& opt = {},
                             Mesh3Report* report = nullptr);

}  // namespace tthex
