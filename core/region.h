// tthex -- a region of space named on the command line: a box or a sphere
// ("box:x0,y0,z0,x1,y1,z1", "sphere:x,y,z,r"), for coarsening, and for the
// size zones and kept regions that later stages take.
#pragma once

#include "core/types.h"

#include <string>

namespace tthex {

struct Region {
  enum class Kind { kBox, kSphere };
  Kind kind = Kind::kBox;
  Point lo = Point::Zero(), hi = Point::Zero();  //!< box corners, lo <= hi
  Point centre = Point::Zero();
  double radius = 0;
  //! Closed: points on the surface are inside.
  [[nodiscard]] bool contains(const Point& p) const;
  //! Euclidean distance from p to the region (0 inside).
  [[nodiscard]] double distance(const Point& p) const;
};

//! Parses "box:x0,y0,z0,x1,y1,z1" (corners in any order) or
//! "sphere:x,y,z,r". `option` names the flag in messages.
//! \throw InvalidInput naming the spec and what is wrong
Region parse_region(const std::string& spec,
                    const std::string& option = "--region");

}  // namespace tthex
