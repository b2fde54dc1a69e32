// tthex -- closed triangle surfaces: STL/OFF input and solid checks.
#pragma once

#include "core/types.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tthex {

//! An indexed triangle surface (vertices merged), as read from STL or OFF.
struct TriSurface {
  std::vector<Point> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  //! An OFF file's faces as read, when one of them has more than 3
  //! vertices (else empty); `triangles` is their fan split. TetGen meshes
  //! each polygon as one facet and triangulates it itself: a fan-split
  //! polygon's needles make TetGen's quality refinement cascade (the double
  //! torus: 18,402 tets from its polygons, 2.4M from their fans). Their
  //! orientation is not kept in step with the triangles' (TetGen needs
  //! none); an operation that makes a new surface leaves them empty.
  std::vector<std::vector<std::uint32_t>> polygons;
};

//! Reads .stl (ASCII or binary, decided by the size 84 + 50n) or .off
//! (polygons fan-split), chosen by extension and confirmed by content.
//! \throw InvalidInput naming the file, line and problem (truncated, NaN, ...)
//! \throw IoError when the file cannot be read
TriSurface read_surface(const std::string& path);
TriSurface read_stl(const std::string& path);
TriSurface read_off(const std::string& path);

//! What check_solid() found.
struct SurfaceReport {
  std::size_t vertices = 0, triangles = 0;
  std::size_t border_edges = 0;          //!< edges with one triangle (open)
  std::size_t nonmanifold_edges = 0;     //!< edges with 3+ triangles
  std::size_t nonmanifold_vertices = 0;  //!< pinched vertices
  std::size_t degenerate_triangles = 0;  //!< zero area or repeated vertex
  std::size_t self_intersections = 0;    //!< intersecting triangle pairs
  //! Edges with two triangles that traverse it in the same direction
  //! (inconsistent orientation; require_solid() repairs it).
  std::size_t misoriented_edges = 0;
  std::size_t components = 0;
  double volume = 0;  //!< enclosed volume (when closed)
  double area = 0;
  [[nodiscard]] bool ok() const {
    return border_edges == 0 && nonmanifold_edges == 0 &&
           nonmanifold_vertices == 0 && degenerate_triangles == 0 &&
           self_intersections == 0 && misoriented_edges == 0 && triangles > 0;
  }
  //! One line naming every problem and its count, e.g.
  //! "open surface: 136 border edges".
  [[nodiscard]] std::string describe() const;
};

//! Checks that the surface bounds a solid (CGAL Polygon Mesh Processing).
SurfaceReport check_solid(const TriSurface& s);

//! check_solid(), then throws TopologyError("<name>: <describe()>") unless ok.
//! Orients the triangles outward when the surface is closed but inward:
//! each component is made consistently oriented and then flipped so that
//! the surface bounds its solid (a cavity's shell faces inward).
//! \return the report of the (re-oriented) surface; volume is positive.
SurfaceReport require_solid(TriSurface& s, const std::string& name);

//! Signed volume enclosed by the triangles (positive when oriented outward).
double signed_volume(const TriSurface& s);

}  // namespace tthex
