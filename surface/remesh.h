// tthex -- surface remeshing before tetrahedralization, and the fidelity of
// a mesh's boundary to the input surface. CGAL Polygon Mesh Processing
// behind this interface (surface/remesh.cpp is the only file that includes
// it for these).
#pragma once

#include "core/hex_mesh.h"
#include "surface/surface.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tthex {

struct RemeshOptions {
  //! An edge is a feature (crease) when the normals of its two triangles
  //! differ by more than this angle, in degrees (0 < angle < 180).
  double feature_angle_deg = 35;
  //! The longest target edge length (--edge-size); 0 = the bounding-box
  //! diagonal / 30.
  double max_edge = 0;
  //! The largest distance a patch's triangles may leave the input by, on
  //! its most curved part or across its sharpest non-feature crease
  //! (docs/meshing.md); 0 = 7e-4 of the diagonal.
  double chord_tolerance = 0;
  //! The shortest target edge length; 0 = max_edge / 64.
  double min_edge = 0;
  //! Largest ratio between the target lengths of two patches that share a
  //! feature edge (>= 1): the sizing is graded across patches.
  double grading = 2;
  //! Iterations of split/collapse/flip/relax/project per patch.
  int iterations = 3;
  //! Refuse (InvalidInput) when the estimated triangle count (each patch's
  //! area / the area of an equilateral triangle of its length) exceeds it.
  std::size_t max_triangles = 5'000'000;
};

struct RemeshReport {
  std::size_t triangles_in = 0, triangles_out = 0;
  std::size_t patches = 0;        //!< surface patches between feature edges
  std::size_t feature_edges = 0;  //!< input feature edges
  std::size_t corners = 0;        //!< fixed vertices (3+ features, or a kink)
  double min_length = 0, max_length = 0;  //!< of the patches' targets
  double mean_edge = 0;                   //!< mean edge length of the result
  double diagonal = 0;                    //!< of the input's bounding box
  double volume_change_rel = 0;           //!< (V_out - V_in) / V_in
  //! pairs of crossing triangles the remeshing left, which the repair
  //! removed (their neighbourhood refilled within 1e-3 of the diagonal)
  std::size_t crossings_repaired = 0;
  //! edges inside a patch flipped after the passes (Delaunay flips)
  std::size_t edges_flipped = 0;
  double min_angle_deg = 0;  //!< the result's smallest triangle angle
  double seconds = 0;
};

//! Remeshes s into near-equilateral triangles whose vertices lie on s:
//! feature edges (feature_angle_deg) become polylines along which vertices
//! slide, split and collapse; vertices where 3+ features meet, or where a
//! feature polyline turns by more than the feature angle, stay fixed. Each
//! patch between features gets its own target length (docs/meshing.md):
//! the smallest over its edges of sqrt(27 tol / (8 kappa)) and
//! 3 tol / sin(crease angle), clamped to [min_edge, max_edge], then limited
//! to `grading` times its neighbours' and rounded down to a step of sqrt 2.
//! \pre s passed require_solid() (closed, manifold, oriented outward)
//! \throw TopologyError when the result is not a solid (closed, manifold,
//! no self-intersection), InvalidInput for bad options or a triangle
//! estimate above max_triangles, BackendError when CGAL fails
TriSurface remesh_surface(const TriSurface& s, const RemeshOptions& opt = {},
                          RemeshReport* report = nullptr);

//! How close a surface (a mesh's boundary) stays to a reference surface.
struct SurfaceFidelity {
  double hausdorff = 0;           //!< two-sided Hausdorff distance
  double diagonal = 0;            //!< the reference's bounding-box diagonal
  double hausdorff_rel = 0;       //!< hausdorff / diagonal
  double volume_change_rel = 0;   //!< (V_other - V_ref) / V_ref
  std::size_t feature_edges = 0;  //!< the reference's feature edges
  //! Of those, the ones whose midpoint and quarter points lie within
  //! 1e-3 diagonal of a feature edge of the other surface.
  std::size_t feature_edges_kept = 0;
};

//! Two-sided Hausdorff distance, volume change and feature edges kept, the
//! features of both surfaces detected at feature_angle_deg. The distance is
//! exact (AABB tree) at sample points: every vertex and a barycentric grid
//! on each triangle with a spacing of about the other surface's mean edge
//! (2 to 32 steps per edge). CGAL's bounded-error Hausdorff distance
//! does not finish in minutes on surfaces that coincide (a hex boundary on
//! its input), hence the sampling. Both must be closed triangle surfaces.
//! \throw InvalidInput when either is empty
SurfaceFidelity compare_surfaces(const TriSurface& reference,
                                 const TriSurface& other,
                                 double feature_angle_deg = 35);

//! The boundary faces of m as triangles (each quad split along its 0-2
//! diagonal), outward, with m's boundary nodes renumbered densely.
//! \pre m.has_adjacency()
TriSurface boundary_triangles(const HexMesh& m);

//! Length of the bounding-box diagonal of s's points.
double bbox_diagonal(const TriSurface& s);

//! The creases, the rule of --feature-angle: the edges (i < j, sorted)
//! whose two triangles' normals differ by more than angle_deg (CGAL's
//! sharp-edge detection, as the remeshing and the fidelity stage use it).
//! \pre s passed require_solid() (closed, manifold, oriented)
std::vector<std::pair<std::uint32_t, std::uint32_t>> crease_edges(
    const TriSurface& s, double angle_deg);

namespace detail {
//! remesh_surface()'s last step, for its test: crossing triangles removed
//! with a ring around them and the holes refilled within 1e-3 of
//! `diagonal` (PMP's remove_self_intersections). Returns the crossing pairs
//! found before; the result may still fail check_solid().
std::size_t repair_crossings(TriSurface& s, double diagonal);
}  // namespace detail

}  // namespace tthex
