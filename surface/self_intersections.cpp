// Self-intersection test. CGAL 5.5's Polygon_mesh_processing::
// self_intersections() needs a FaceGraph (e.g. a Surface_mesh), which cannot
// hold the non-manifold soups that check_solid() must still examine, and
// 5.5 has no triangle-soup variant. So we run CGAL's box_self_intersection_d
// on the triangle boxes with PMP's own pair test (do_faces_intersect in
// CGAL/Polygon_mesh_processing/self_intersections.h), keyed on vertex
// indices instead of halfedges. This is the only file that includes CGAL.

#include "surface/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

namespace tthex::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<
    double, 3, std::uint32_t, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;

// True when triangles t and u (vertex indices, points p) meet in more than
// a shared vertex or edge.
bool faces_intersect(const std::array<std::uint32_t, 3>& t,
                     const std::array<std::uint32_t, 3>& u,
                     const std::vector<P3>& p) {
  int shared = 0, ti[3], ui[3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (t[i] == u[j]) {
        ti[shared] = i;
        ui[shared] = j;
        ++shared;
      }
  if (shared == 3) return true;  // the same triangle twice
  if (shared == 2) {
    // shared edge (a,b): overlap iff the opposite vertices are coplanar with
    // it and on the same side
    const P3& a = p[t[ti[0]]];
    const P3& b = p[t[ti[1]]];
    const P3& r = p[t[3 - ti[0] - ti[1]]];
    const P3& s = p[u[3 - ui[0] - ui[1]]];
    return CGAL::coplanar(a, b, r, s) &&
           CGAL::coplanar_orientation(a, b, r, s) == CGAL::POSITIVE;
  }
  const K::Triangle_3 tt(p[t[0]], p[t[1]], p[t[2]]);
  const K::Triangle_3 uu(p[u[0]], p[u[1]], p[u[2]]);
  if (shared == 1) {
    // shared vertex: intersect iff an opposite edge meets the other triangle
    const int i = ti[0], j = ui[0];
    const K::Segment_3 st(p[t[(i + 1) % 3]], p[t[(i + 2) % 3]]);
    const K::Segment_3 su(p[u[(j + 1) % 3]], p[u[(j + 2) % 3]]);
    return CGAL::do_intersect(tt, su) || CGAL::do_intersect(uu, st);
  }
  return CGAL::do_intersect(tt, uu);
}

}  // namespace

std::vector<std::pair<std::uint32_t, std::uint32_t>> self_intersecting_pairs(
    const TriSurface& s, const std::vector<char>& skip) {
  std::vector<P3> p;
  p.reserve(s.points.size());
  for (const Point& q : s.points) p.emplace_back(q.x(), q.y(), q.z());

  std::vector<Box> boxes;
  boxes.reserve(s.triangles.size());
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    if (skip[t]) continue;
    const auto& v = s.triangles[t];
    boxes.emplace_back(p[v[0]].bbox() + p[v[1]].bbox() + p[v[2]].bbox(), t);
  }
  std::vector<const Box*> ptr;
  ptr.reserve(boxes.size());
  for (const Box& b : boxes) ptr.push_back(&b);

  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  auto callback = [&](const Box* a, const Box* b) {
    const std::uint32_t i = a->info(), j = b->info();
    if (faces_intersect(s.triangles[i], s.triangles[j], p))
      out.emplace_back(std::min(i, j), std::max(i, j));
  };
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(
      ptr.begin(), ptr.end(), callback, std::ptrdiff_t(2000));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace tthex::detail
