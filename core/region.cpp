#include "core/region.h"

#include "core/error.h"
#include "core/parse.h"

#include <algorithm>
#include <cmath>

namespace tthex {

bool Region::contains(const Point& p) const {
  if (kind == Kind::kSphere)
    return (p - centre).squaredNorm() <= radius * radius;
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

double Region::distance(const Point& p) const {
  if (kind == Kind::kSphere) return std::max(0.0, (p - centre).norm() - radius);
  const Point out = (lo - p).cwiseMax(p - hi).cwiseMax(Point::Zero());
  return out.norm();
}

Region parse_region(const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest =
      colon == std::string::npos ? "" : spec.substr(colon + 1);
  Region r;
  if (kind == "box") {
    const auto v = parse_reals(rest, option + " box", 6);
    r.lo =
        Point(std::min(v[0], v[3]), std::min(v[1], v[4]), std::min(v[2], v[5]));
    r.hi =
        Point(std::max(v[0], v[3]), std::max(v[1], v[4]), std::max(v[2], v[5]));
  } else if (kind == "sphere") {
    const auto v = parse_reals(rest, option + " sphere", 4);
    if (!(v[3] > 0))
      throw InvalidInput(option + " " + spec + ": the radius must be > 0");
    r.kind = Region::Kind::kSphere;
    r.centre = Point(v[0], v[1], v[2]);
    r.radius = v[3];
  } else {
    throw InvalidInput(option +
                       ": expected box:x0,y0,z0,x1,y1,z1 or sphere:x,y,z,r, "
                       "got '" +
                       spec + "'");
  }
  return r;
}

}  // namespace tthex
