// Size zones of the tet stage: their specs, the target edge length they set,
// and the tets they add (for the hex-count estimate before TetGen runs).
#include "core/error.h"
#include "core/parse.h"
#include "surface/remesh.h"
#include "tetmesh/patch_distance.h"
#include "tetmesh/tetrahedralize.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace tthex {

namespace {

constexpr double kPi = std::numbers::pi;

// A near: zone: the patch's file read and its distance tree built.
SizeZone parse_near_zone(const std::string& spec, const std::string& option,
                         const std::string& file) {
  SizeZone z;
  TriSurface patch;
  try {
    patch = read_surface(file);
    z.patch = std::make_shared<const PatchDistance>(patch);
  } catch (const Error& e) {
    throw InvalidInput(option + " " + spec + ": " + e.what());
  }
  z.region.lo = z.patch->lo();
  z.region.hi = z.patch->hi();
  return z;
}

// The zone's volume grows by surface(d) dd at distance d (Steiner's formula
// for a convex body; both sides of a patch, its rim left out).
double shell_area(const SizeZone& z, double d) {
  if (z.patch) return 2 * z.patch->area() + 4 * kPi * d * d;
  if (z.region.kind == Region::Kind::kSphere)
    return 4 * kPi * std::pow(z.region.radius + d, 2);
  const Point e = z.region.hi - z.region.lo;
  return 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) +
         2 * kPi * (e.x() + e.y() + e.z()) * d + 4 * kPi * d * d;
}

double zone_volume(const SizeZone& z) {
  if (z.patch) return 0;
  if (z.region.kind == Region::Kind::kSphere)
    return 4.0 / 3 * kPi * std::pow(z.region.radius, 3);
  return (z.region.hi - z.region.lo).prod();
}

// The winding number of the closed surface s around p (solid angles of
// its triangles, Van Oosterom and Strackee's formula, over 4 pi).
double winding_number(const TriSurface& s, const Point& p) {
  double total = 0;
  for (const auto& t : s.triangles) {
    const Point a = s.points[t[0]] - p, b = s.points[t[1]] - p,
                c = s.points[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den =
        la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * kPi);
}

}  // namespace

bool zone_reaches_solid(const SizeZone& z, const TriSurface& solid,
                        const PatchDistance& surface_distance) {
  Point centre;
  double radius;
  if (z.patch || z.region.kind == Region::Kind::kBox) {
    centre = 0.5 * (z.region.lo + z.region.hi);
    radius = 0.5 * (z.region.hi - z.region.lo).norm() + (z.patch ? z.size : 0);
  } else {
    centre = z.region.centre;
    radius = z.region.radius;
  }
  return surface_distance(centre) <= radius ||
         winding_number(solid, centre) > 0.5;
}

double SizeZone::distance(const Point& p) const {
  return patch ? (*patch)(p) : region.distance(p);
}

bool SizeZone::contains(const Point& p) const {
  return patch ? (*patch)(p) <= size : region.contains(p);
}

SizeZone parse_size_zone(const std::string& spec, const std::string& option) {
  const auto colon = spec.rfind(':');
  const bool near = spec.compare(0, 5, "near:") == 0;
  if (std::count(spec.begin(), spec.end(), ':') < 2 || (near && colon <= 5))
    throw InvalidInput(option +
                       ": expected box:x0,y0,z0,x1,y1,z1:H, sphere:x,y,z,r:H "
                       "or near:FILE:H, got '" +
                       spec + "'");
  // the size first: a malformed number is named before a file is read
  const double size =
      parse_real(spec.substr(colon + 1), option + " " + spec + ": the size");
  if (!(size > 0))
    throw InvalidInput(option + " " + spec + ": the size must be > 0");
  SizeZone z;
  if (near)
    z = parse_near_zone(spec, option, spec.substr(5, colon - 5));
  else
    z.region = parse_region(spec.substr(0, colon), option);
  z.size = size;
  z.spec = spec;
  return z;
}

double edge_volume_bound(double h) {
  return kRegularTetsPerBound * h * h * h / (6.0 * std::sqrt(2.0));
}

double bound_edge_size(double v) {
  return std::cbrt(6.0 * std::sqrt(2.0) * v / kRegularTetsPerBound);
}

double target_edge_size(const TetOptions& opt, const Point& p) {
  double h = opt.edge_size > 0 ? opt.edge_size
                               : std::numeric_limits<double>::infinity();
  for (const SizeZone& z : opt.zones)
    h = std::min(h, z.size + (opt.grading - 1) * z.distance(p));
  return h;
}

double zone_tets_estimate(const TetOptions& opt, double far, double reach,
                          double tets_per_bound) {
  // tets per unit volume where the edge is h
  auto density = [&](double h) {
    return tets_per_bound / edge_volume_bound(h) -
           (std::isfinite(far) ? tets_per_bound / edge_volume_bound(far) : 0);
  };
  const double g = opt.grading - 1;
  double total = 0;
  for (const SizeZone& z : opt.zones) {
    if (!(z.size < far)) continue;  // no finer than the rest
    total += zone_volume(z) * density(z.size);
    // midpoint rule over steps of h in geometric progression: the density
    // falls as 1/h^3, so equal ratios of h carry comparable shares
    const double d_end = std::min(reach, (far - z.size) / g);
    if (!(d_end > 0)) continue;
    const int n = 200;
    const double q = std::pow((z.size + g * d_end) / z.size, 1.0 / n);
    for (int i = 0; i < n; ++i) {
      const double h0 = z.size * std::pow(q, i), h1 = h0 * q;
      const double hm = std::sqrt(h0 * h1), dm = (hm - z.size) / g;
      total += shell_area(z, dm) * density(hm) * (h1 - h0) / g;
    }
  }
  return total;
}

HexEstimate estimate_hexes(const TriSurface& s, const TetOptions& opt,
                           bool kept_surface) {
  // from the surface alone, about 0.05 n^1.5 tets for n triangles (cube and
  // joint, remeshed: 0.044 and 0.038)
  constexpr double kTetsPerTriangle15 = 0.05;
  HexEstimate e;
  e.volume = std::abs(signed_volume(s));
  e.triangles = s.triangles.size();
  const double bound = opt.max_volume > 0  ? opt.max_volume
                       : opt.edge_size > 0 ? edge_volume_bound(opt.edge_size)
                                           : 0;
  e.by_volume = bound > 0 ? kTetsPerBound * e.volume / bound : 0;
  e.by_surface =
      kept_surface
          ? kTetsPerTriangle15 * std::pow(static_cast<double>(e.triangles), 1.5)
          : 0;
  // the zones' extra tets, their growth cut at the solid's diagonal
  const double far = opt.edge_size > 0 ? opt.edge_size
                     : bound > 0       ? bound_edge_size(bound)
                                 : std::numeric_limits<double>::infinity();
  e.by_zones = zone_tets_estimate(opt, far, bbox_diagonal(s), kTetsPerBound);
  e.hexes = 4 * (std::max(e.by_volume, e.by_surface) + e.by_zones);
  return e;
}

std::string describe(const HexEstimate& e, const std::string& zones) {
  char b[320];
  std::snprintf(b, sizeof b,
                "about %.3g hexes estimated (4 per tet; tets: %.3g from the "
                "volume %.4g over the volume bound, %.3g from %zu surface "
                "triangles, %.3g more in the %s)",
                e.hexes, e.by_volume, e.volume, e.by_surface, e.triangles,
                e.by_zones, zones.c_str());
  return b;
}

std::string estimate_refusal(const HexEstimate& e, std::size_t max_hexes,
                             const HexBoundWords& w) {
  if (!(e.hexes > static_cast<double>(max_hexes))) return {};
  return describe(e, w.zones) + ", more than " + w.max_hexes + " " +
         std::to_string(max_hexes) + ": give a larger " + w.edge_size +
         " or zone size";
}

std::string count_refusal(std::size_t tets, double estimate,
                          std::size_t max_hexes, const HexBoundWords& w) {
  const std::size_t hexes = 4 * tets;
  if (hexes <= max_hexes) return {};
  char b[96];
  std::snprintf(b, sizeof b, " (estimated before: %.3g)", estimate);
  return "the mesher made " + std::to_string(tets) + " tets, " +
         std::to_string(hexes) + " hexes, more than " + w.max_hexes + " " +
         std::to_string(max_hexes) + b + ": give a larger " + w.edge_size +
         ", " + w.remesh + " or raise " + w.max_hexes;
}

std::size_t added_points_for(std::size_t max_hexes) {
  return static_cast<std::size_t>(
      std::max(1.0, static_cast<double>(max_hexes) / kHexesPerAddedPoint));
}

}  // namespace tthex
