// tthex -- tetrahedralization of a closed surface (TetGen's library).
#pragma once

#include "core/region.h"
#include "core/tet_mesh.h"
#include "surface/surface.h"

#include <memory>
#include <string>
#include <vector>

namespace tthex {

class PatchDistance;

//! A size zone: inside the region (or on the patch) the tets' target edge
//! length is `size`.
struct SizeZone {
  //! A box or sphere; for a near: zone, the patch's bounding box.
  Region region;
  double size = 0;
  //! A near: zone's patch; null for a box or sphere.
  std::shared_ptr<const PatchDistance> patch;
  std::string spec;  //!< as given, for messages
  //! Distance from p to the zone (0 inside a box or sphere, or on the
  //! patch).
  [[nodiscard]] double distance(const Point& p) const;
  //! The zone proper, where the mesh is fine: inside a box or sphere, or
  //! within `size` of a near: zone's patch (one element's band).
  [[nodiscard]] bool contains(const Point& p) const;
};

struct TetOptions {
  //! Maximum tet volume (TetGen -a); 0 = no bound.
  double max_volume = 0;
  //! Target edge length h; sets max_volume = edge_volume_bound(h) when
  //! max_volume is 0; 0 = none.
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
  //! TetGen's -S: at most this many points added to the input's; 0 = no
  //! bound. Near a surface's small angles (needle triangles, close facets)
  //! TetGen's quality refinement can add points by the million before its
  //! bound holds, and no estimate from the sizes foresees it: a run that
  //! uses the whole budget has met neither its quality nor its size bound,
  //! and tetrahedralize() refuses it (LimitExceeded) instead of returning
  //! it.
  std::size_t max_added_points = 0;
  //! Seconds each TetGen run may take; 0 = no limit. The point budget
  //! bounds the points TetGen adds, not a loop that adds none: on a
  //! remeshed double torus TetGen sat for 14 minutes in "splitting
  //! encroached subfaces" with 628 points added. At the limit TetGen is
  //! stopped (it runs in a child process) and tetrahedralize() throws
  //! LimitExceeded.
  double time_limit_seconds = 0;
  //! Whether TetGen may split the boundary triangles where its quality
  //! bound needs it; false is TetGen's -Y (the tets' boundary is the input
  //! triangulation itself). Splits are what lets TetGen mesh an exporter's
  //! needles at all; a remeshed surface needs none, and on the remeshed
  //! fandisk its splits (154,138 -> 183,202 boundary triangles) lowered the
  //! surface cap from 0.333 to 0.241 and added 26 % more tets. (The
  //! bisection of tets TetGen leaves above the volume bound may still split
  //! a boundary triangle: on the input's plane, so the shape is the same.)
  bool split_boundary = true;
  //! Print TetGen's own output.
  bool verbose = false;
  //! Where the mesh must be finer than edge_size (or than no bound): the
  //! target edge length at x is the smallest of edge_size (when set) and
  //! zone.size + (grading - 1) * distance(x, zone) over the zones, so sizes
  //! grow by the factor `grading` per layer of elements away from a zone.
  //! Needs quality meshing (radius_edge > 0): TetGen asks for sizes only
  //! while it refines.
  std::vector<SizeZone> zones = {};
  double grading = 1.3;  //!< > 1
};

//! Parses "box:x0,y0,z0,x1,y1,z1:H", "sphere:x,y,z,r:H" or
//! "near:FILE:H" (FILE an .off or .stl patch, read here) with its edge
//! length H > 0. \throw InvalidInput naming the spec
SizeZone parse_size_zone(const std::string& spec,
                         const std::string& option = "--size");

//! TetGen's refinement splits a tet whose volume exceeds its bound, and
//! leaves most tets far below it: with the bound at a regular tet's volume
//! of edge h, h^3 / (6 sqrt 2), the tets' mean edge came out 0.6-0.7 h, so
//! the mesh had 3-4 times the tets asked for. The bound is therefore this
//! many regular tets' volumes; on the cube it gives mean edges of 0.95-1.03
//! h for h from 0.08 to 0.25 of its side 2 (docs/meshing.md).
inline constexpr double kRegularTetsPerBound = 2.5;

//! The volume bound (TetGen -a, and the size zones' pointwise rule) whose
//! tets come out with mean edge about h.
double edge_volume_bound(double h);

//! The inverse: the target edge a volume bound v stands for.
double bound_edge_size(double v);

//! The target tet edge length at p under opt (inf where nothing bounds it).
double target_edge_size(const TetOptions& opt, const Point& p);

//! Whether zone z can reach the solid bounded by `solid` (closed, oriented
//! outward), given the distance to its surface: the zone's centre lies
//! inside (winding number above 1/2), or the surface comes within the
//! zone's circumscribed radius of that centre (a sphere's radius; a box's
//! or a patch's bounding box's half diagonal, plus H for a patch). Never
//! false for a zone that overlaps the solid; may be true for a box whose
//! corner region misses it.
bool zone_reaches_solid(const SizeZone& z, const TriSurface& solid,
                        const PatchDistance& surface_distance);

//! The number of tets the zones add to a uniform mesh of edge `far` (inf:
//! no far size; the growth is then cut at distance `reach`), at
//! `tets_per_bound` tets per edge_volume_bound() of the local edge:
//! the integral over the space around each zone of the difference in tet
//! density, the zone's volume at distance d taken from Steiner's formula
//! (exact for a box or sphere, the two sides of the patch for near:). A
//! zone outside the solid counts in full, so this is an upper estimate.
double zone_tets_estimate(const TetOptions& opt, double far, double reach,
                          double tets_per_bound);

//! The default bound on the hexes a request may make (`tthex mesh
//! --max-hexes`, the Python module's max_hexes): every front end that
//! meshes refuses above it, from the estimate before meshing and from the
//! count after.
inline constexpr std::size_t kDefaultMaxHexes = 20'000'000;

//! The hexes a request will make (4 per tet), estimated before meshing.
//! Tets: kTetsPerBound per volume bound (edge_volume_bound() of
//! opt.edge_size, or opt.max_volume); from a kept surface, about 0.05 n^1.5
//! for n triangles (TetGen refines to its triangles); the larger of the two,
//! plus zone_tets_estimate() for the size zones. A kept surface with poor
//! triangles can refine far beyond it: the count after meshing decides.
struct HexEstimate {
  double volume = 0;      //!< the solid's volume
  double by_volume = 0;   //!< tets from the volume over the bound
  double by_surface = 0;  //!< tets from the kept surface's triangles
  double by_zones = 0;    //!< tets the size zones add
  std::size_t triangles = 0;
  double hexes = 0;  //!< 4 (max(by_volume, by_surface) + by_zones)
};
//! Tets per bound volume: TetGen's refinement leaves most tets well below
//! the bound, whatever the bound (the cube measures 2.1-2.8).
inline constexpr double kTetsPerBound = 2.5;
HexEstimate estimate_hexes(const TriSurface& s, const TetOptions& opt,
                           bool kept_surface);
//! "about N hexes estimated (4 per tet; tets: ...)": the estimate's parts,
//! for a refusal's message; `zones` names the size zones in the words of
//! the front end ("--size zones", "sizes").
std::string describe(const HexEstimate& e, const std::string& zones);

//! A front end's words for what the refusals below advise (the CLI's
//! options or the Python module's arguments).
struct HexBoundWords {
  std::string max_hexes;  //!< "--max-hexes"
  std::string edge_size;  //!< "--edge-size"
  std::string zones;      //!< "--size zones"
  std::string remesh;     //!< "remesh the surface (--remesh)"
};
//! The one bound on a request's hexes that every front end shares: the
//! refusal when the estimate is over max_hexes, before the mesher runs,
//! and when the tets made are (the estimate cannot foresee a refinement
//! that the surface's small angles drive); "" when within it.
std::string estimate_refusal(const HexEstimate& e, std::size_t max_hexes,
                             const HexBoundWords& w);
std::string count_refusal(std::size_t tets, double estimate,
                          std::size_t max_hexes, const HexBoundWords& w);

//! TetGen's -S budget (TetOptions::max_added_points) for at most max_hexes
//! hexes: 4 hexes per tet and about 4.8 tets per point (the double torus:
//! 2,403,696 tets on 498,016 points), so one added point per 16 hexes lets
//! TetGen reach about 1.2 times max_hexes before it stops; the exact count
//! after it decides below that.
inline constexpr double kHexesPerAddedPoint = 16;
std::size_t added_points_for(std::size_t max_hexes);

//! What tetrahedralize() did besides running TetGen once.
struct TetgenReport {
  std::string switches;  //!< TetGen's switches of the run kept
  //! tets that TetGen's optimisation grew past the volume bound, and the
  //! edges bisected to bring them under it (tetmesh/bisect.h)
  std::size_t oversized = 0, bisected_edges = 0;
  std::size_t flat_removed = 0;  //!< flat boundary tets removed
};

//! Tetrahedralizes the solid bounded by s, which must be closed and
//! non-self-intersecting (check with require_solid()). Every tet is
//! positively oriented. TetGen's failures become BackendError.
//! When a volume bound is not met after TetGen's optimisation, the tets
//! over it are bisected (bisect_oversized()); only if that fails does TetGen
//! run again, without -O.
//! A flat tet (normalized volume under 1e-10, flat to rounding) that TetGen
//! leaves against the boundary is removed, as repair_tet_mesh() removes one
//! (its 4 hexes could not be valid, and smoothing may not move its nodes).
//! One inside the solid stays (smoothing moves its nodes apart).
//! \throw BackendError naming TetGen's error; LimitExceeded when TetGen
//! used all of opt.max_added_points or ran out of opt.time_limit_seconds
TetMesh tetrahedralize(const TriSurface& s, const TetOptions& opt = {},
                       TetgenReport* report = nullptr);

//! The TetGen switch string that tetrahedralize() uses, for logs.
std::string tetgen_switches(const TetOptions& opt);

}  // namespace tthex
