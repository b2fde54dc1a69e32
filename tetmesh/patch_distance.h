// tthex -- the distance from a point to a triangle patch (a near: size zone),
// CGAL's AABB tree behind one seam: only patch_distance.cpp includes CGAL.
#pragma once

#include "core/types.h"
#include "surface/surface.h"

#include <memory>

namespace tthex {

//! Unsigned Euclidean distance to the triangles of a patch (open or closed,
//! any orientation). Queries are const and may run concurrently.
class PatchDistance {
 public:
  //! \throw InvalidInput when the patch has no triangle with area
  explicit PatchDistance(const TriSurface& patch);
  ~PatchDistance();
  PatchDistance(const PatchDistance&) = delete;
  PatchDistance& operator=(const PatchDistance&) = delete;
  [[nodiscard]] double operator()(const Point& p) const;
  //! The patch's bounding box.
  [[nodiscard]] const Point& lo() const { return lo_; }
  [[nodiscard]] const Point& hi() const { return hi_; }
  //! Total triangle area.
  [[nodiscard]] double area() const { return area_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Point lo_, hi_;
  double area_ = 0;
};

}  // namespace tthex
