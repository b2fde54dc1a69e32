// tthex -- exact geometric predicates (CGAL's filtered exact kernel behind a
// seam: only predicates.cpp includes CGAL).
#pragma once

#include "core/types.h"

namespace tthex {

//! Sign of det[b-a, c-a, d-a] computed exactly: +1, 0 or -1.
int orient3d(const Point& a, const Point& b, const Point& c, const Point& d);

//! True when a, b, c are exactly collinear.
bool collinear(const Point& a, const Point& b, const Point& c);

}  // namespace tthex
