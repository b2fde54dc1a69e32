#include "core/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace tthex {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
K::Point_3 cg(const Point& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

int orient3d(const Point& a, const Point& b, const Point& c, const Point& d) {
  // CGAL::orientation(p,q,r,s) is POSITIVE when s lies on the positive side
  // of the plane (p,q,r), i.e. det[q-p, r-p, s-p] > 0.
  const auto o = CGAL::orientation(cg(a), cg(b), cg(c), cg(d));
  return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0);
}

bool collinear(const Point& a, const Point& b, const Point& c) {
  return CGAL::collinear(cg(a), cg(b), cg(c));
}

}  // namespace tthex
