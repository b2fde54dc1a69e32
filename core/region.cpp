#include "core/region.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace tthex {

namespace {

std::vector<double> numbers(const std::string& where, const std::string& list,
                            std::size_t n) {
  std::vector<double> v;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(x))
      throw InvalidInput(where + ": not a number: '" + tok + "'");
    v.push_back(x);
  }
  if (v.size() != n)
    throw InvalidInput(where + ": needs " + std::to_string(n) +
                       " numbers, got " + std::to_string(v.size()));
  return v;
}

}  // namespace

bool Region::contains(const Point& p) const {
  if (kind == Kind::kSphere)
    return (p - centre).squaredNorm() <= radius * radius;
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

Region parse_region(const std::string& spec, const std::string& option) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest =
      colon == std::string::npos ? "" : spec.substr(colon + 1);
  Region r;
  if (kind == "box") {
    const auto v = numbers(option + " box", rest, 6);
    r.lo = Point(std::min(v[0], v[3]), std::min(v[1], v[4]),
                 std::min(v[2], v[5]));
    r.hi = Point(std::max(v[0], v[3]), std::max(v[1], v[4]),
                 std::max(v[2], v[5]));
  } else if (kind == "sphere") {
    const auto v = numbers(option + " sphere", rest, 4);
    r.kind = Region::Kind::kSphere;
    r.centre = Point(v[0], v[1], v[2]);
    r.radius = v[3];
  } else {
    throw InvalidInput(option +
                       ": expected box:x0,y0,z0,x1,y1,z1 or sphere:x,y,z,r, "
                       "got '" + spec + "'");
  }
  return r;
}

}  // namespace tthex
