// tthex -- tetrahedralization of a closed surface (TetGen's library).
#pragma once

#include "core/tet_mesh.h"
#include "surface/surface.h"

namespace tthex {

struct TetOptions {
  //! Maximum tet volume (TetGen -a); 0 = no bound.
  double max_volume = 0;
  //! Target edge length h; sets max_volume = h^3 / (6 sqrt 2) (a regular
  //! tet's volume) when max_volume is 0; 0 = none.
  double edge_size = 0;
  //! Radius-edge ratio bound (TetGen -q); 0 disables quality meshing.
  double radius_edge = 1.2;
  //! Minimum dihedral angle in degrees (TetGen -q/angle); 0 = TetGen default.
  double min_dihedral = 0;
  //! TetGen's mesh optimisation (-O) level 0-10 (7 = all operations).
  int optimize_level = 2;
  //! The largest dihedral angle, in degrees, that TetGen's optimisation
  //! works towards (-o/angle): flips and smoothing remove tets with a
  //! larger one where they can. 0 = TetGen's own target
  //! (165 with a quality bound, 179 without).
  double max_dihedral = 0;
  //! Print TetGen's own output.
  bool verbose = false;
};

//! Tetrahedralizes the solid bounded by s, which must be closed and
//! non-self-intersecting (check with require_solid()). Every tet is
//! positively oriented. TetGen's failures become BackendError.
//! When a volume bound is not met after TetGen's optimisation, TetGen runs
//! again with a tighter -a (at last without -O); `switches`, when given,
//! receives the switches of the run whose tets are returned.
//! \throw BackendError naming TetGen's error
TetMesh tetrahedralize(const TriSurface& s, const TetOptions& opt = {},
                       std::string* switches = nullptr);

//! The TetGen switch string that tetrahedralize() uses, for logs.
std::string tetgen_switches(const TetOptions& opt);

}  // namespace tthex
