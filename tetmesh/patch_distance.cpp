// The distance to a near: zone's patch: CGAL's AABB tree of its triangles
// (built once, with the distance-query acceleration, so each query costs a
// few microseconds: TetGen asks for a size at every tet it considers).
#include "tetmesh/patch_distance.h"

#include "core/error.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <limits>
#include <vector>

namespace tthex {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Tri = K::Triangle_3;
using TriIt = std::vector<Tri>::const_iterator;
using Tree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriIt>>>;
}  // namespace

struct PatchDistance::Impl {
  std::vector<Tri> tris;
  Tree tree;
};

PatchDistance::PatchDistance(const TriSurface& patch)
    : impl_(std::make_unique<Impl>()),
      lo_(Point::Constant(std::numeric_limits<double>::infinity())),
      hi_(-lo_) {
  auto cg = [](const Point& p) { return K::Point_3(p.x(), p.y(), p.z()); };
  for (const auto& t : patch.triangles) {
    const Point &a = patch.points[t[0]], &b = patch.points[t[1]],
                &c = patch.points[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (!(area > 0)) continue;  // a degenerate triangle adds no distance
    area_ += area;
    impl_->tris.emplace_back(cg(a), cg(b), cg(c));
    for (const Point* p : {&a, &b, &c}) {
      lo_ = lo_.cwiseMin(*p);
      hi_ = hi_.cwiseMax(*p);
    }
  }
  if (impl_->tris.empty())
    throw InvalidInput("the patch has no triangle with a non-zero area");
  impl_->tree.insert(impl_->tris.begin(), impl_->tris.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

PatchDistance::~PatchDistance() = default;

double PatchDistance::operator()(const Point& p) const {
  return std::sqrt(
      impl_->tree.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
}

}  // namespace tthex
