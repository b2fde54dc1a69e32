// Solid checks on an indexed triangle soup: border, non-manifold and
// misoriented edges, pinched vertices and components from sorted edge
// records and union-find (linear after one sort); degenerate triangles with
// exact predicates; self-intersections through CGAL (self_intersections.cpp).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/predicates.h"
#include "core/union_find.h"
#include "surface/self_intersections.h"
#include "surface/surface.h"

namespace tthex {

namespace {

// One triangle side: the undirected edge (lo, hi), its triangle and whether
// the triangle runs lo -> hi.
struct EdgeRec {
  std::uint32_t lo, hi, tri;
  std::uint8_t corner;  // local index of the side's start vertex
  bool forward;
  bool operator<(const EdgeRec& o) const {
    return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : tri < o.tri);
  }
};

std::vector<EdgeRec> edge_records(const TriSurface& s) {
  std::vector<EdgeRec> e;
  e.reserve(3 * s.triangles.size());
  for (std::uint32_t t = 0; t < s.triangles.size(); ++t) {
    const auto& v = s.triangles[t];
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % 3];
      if (a == b) continue;
      e.push_back({std::min(a, b), std::max(a, b), t, k, a < b});
    }
  }
  std::sort(e.begin(), e.end());
  return e;
}

// Calls f(first, last) for every group of records on the same edge.
template <class F>
void for_each_edge(const std::vector<EdgeRec>& e, F&& f) {
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i + 1;
    while (j < e.size() && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
    f(i, j);
    i = j;
  }
}

void validate_indices(const TriSurface& s) {
  for (std::size_t t = 0; t < s.triangles.size(); ++t)
    for (std::uint32_t v : s.triangles[t])
      if (v >= s.points.size())
        throw InvalidInput("surface triangle " + std::to_string(t) +
                           ": vertex index " + std::to_string(v) +
                           " out of range (" + std::to_string(s.points.size()) +
                           " vertices)");
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Solid angle of triangle (a,b,c) seen from q (Van Oosterom & Strackee).
double solid_angle(const Point& q, const Point& a, const Point& b,
                   const Point& c) {
  const Point x = a - q, y = b - q, z = c - q;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double num = x.dot(y.cross(z));
  const double den =
      lx * ly * lz + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return 2.0 * std::atan2(num, den);
}

// Orients every component consistently, then flips components so that the
// surface bounds a solid: a component nested inside an odd number of others
// (a cavity) gets negative volume, every other one positive. The surface
// must be closed, manifold and free of self-intersections.
void orient_outward(TriSurface& s, const std::string& name) {
  const std::size_t nt = s.triangles.size();
  const auto e = edge_records(s);
  // neighbour across each side, with "same direction" flag
  struct Adj {
    std::uint32_t other;
    bool same;
  };
  std::vector<std::array<Adj, 3>> adj(nt);
  for_each_edge(e, [&](std::size_t i, std::size_t j) {
    if (j - i != 2) return;  // closed manifold: every edge has two sides
    const bool same = e[i].forward == e[i + 1].forward;
    adj[e[i].tri][e[i].corner] = {e[i + 1].tri, same};
    adj[e[i + 1].tri][e[i + 1].corner] = {e[i].tri, same};
  });
  std::vector<std::int8_t> flip(nt, -1);
  std::vector<std::uint32_t> comp(nt, 0), stack;
  std::uint32_t ncomp = 0;
  for (std::uint32_t seed = 0; seed < nt; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    comp[seed] = ncomp;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      for (const Adj& a : adj[t]) {
        const std::int8_t want = static_cast<std::int8_t>(flip[t] ^ a.same);
        if (flip[a.other] < 0) {
          flip[a.other] = want;
          comp[a.other] = ncomp;
          stack.push_back(a.other);
        } else if (flip[a.other] != want) {
          throw TopologyError(name + ": non-orientable surface (triangle " +
                              std::to_string(a.other) + ")");
        }
      }
    }
    ++ncomp;
  }
  for (std::uint32_t t = 0; t < nt; ++t)
    if (flip[t]) std::swap(s.triangles[t][1], s.triangles[t][2]);

  // per-component signed volume, bounding box and a sample point
  const Point o = s.points[s.triangles[0][0]];
  std::vector<double> vol(ncomp, 0.0);
  std::vector<Eigen::AlignedBox<double, 3>> box(ncomp);
  std::vector<Point> sample(ncomp);
  for (std::uint32_t t = 0; t < nt; ++t) {
    const auto& v = s.triangles[t];
    const Point &a = s.points[v[0]], &b = s.points[v[1]], &c = s.points[v[2]];
    vol[comp[t]] += (a - o).dot((b - o).cross(c - o)) / 6.0;
    for (const Point* p : {&a, &b, &c}) box[comp[t]].extend(*p);
    sample[comp[t]] = a;
  }
  std::vector<int> depth(ncomp, 0);
  if (ncomp > 1) {
    std::vector<std::vector<std::uint32_t>> tris(ncomp);
    for (std::uint32_t t = 0; t < nt; ++t) tris[comp[t]].push_back(t);
    for (std::uint32_t c = 0; c < ncomp; ++c)
      for (std::uint32_t d = 0; d < ncomp; ++d) {
        if (c == d || !box[d].contains(sample[c])) continue;
        double w = 0;
        for (std::uint32_t t : tris[d]) {
          const auto& v = s.triangles[t];
          w += solid_angle(sample[c], s.points[v[0]], s.points[v[1]],
                           s.points[v[2]]);
        }
        if (std::abs(w) > 2.0 * std::numbers::pi) ++depth[c];
      }
  }
  std::vector<char> flip_comp(ncomp);
  for (std::uint32_t c = 0; c < ncomp; ++c)
    flip_comp[c] = (vol[c] < 0) == (depth[c] % 2 == 0);
  for (std::uint32_t t = 0; t < nt; ++t)
    if (flip_comp[comp[t]]) std::swap(s.triangles[t][1], s.triangles[t][2]);
}

}  // namespace

double signed_volume(const TriSurface& s) {
  if (s.triangles.empty()) return 0;
  validate_indices(s);
  // relative to a surface point: less cancellation far from the origin
  const Point o = s.points[s.triangles[0][0]];
  double sum = 0, comp = 0;  // Kahan
  for (const auto& v : s.triangles) {
    const double y =
        (s.points[v[0]] - o)
                .dot((s.points[v[1]] - o).cross(s.points[v[2]] - o)) /
            6.0 -
        comp;
    const double u = sum + y;
    comp = (u - sum) - y;
    sum = u;
  }
  return sum;
}

SurfaceReport check_solid(const TriSurface& s) {
  validate_indices(s);
  SurfaceReport r;
  const std::size_t nt = s.triangles.size();
  r.triangles = nt;
  std::vector<char> used(s.points.size(), 0);
  for (const auto& v : s.triangles)
    for (std::uint32_t i : v) used[i] = 1;
  r.vertices =
      static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  if (nt == 0) return r;

  std::vector<char> degenerate(nt, 0);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& v = s.triangles[t];
    const Point &a = s.points[v[0]], &b = s.points[v[1]], &c = s.points[v[2]];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || collinear(a, b, c))
      degenerate[t] = 1;
    r.area += 0.5 * (b - a).cross(c - a).norm();
  }
  r.degenerate_triangles = static_cast<std::size_t>(
      std::count(degenerate.begin(), degenerate.end(), 1));
  r.volume = signed_volume(s);

  const auto e = edge_records(s);
  UnionFind tri_uf(nt), corner_uf(3 * nt);
  auto corner = [](const EdgeRec& x, bool end) {
    // corner slot of the record's lo (end=false) or hi (end=true) vertex
    const std::uint32_t k = (x.forward != end) ? x.corner : (x.corner + 1) % 3;
    return 3 * x.tri + k;
  };
  for_each_edge(e, [&](std::size_t i, std::size_t j) {
    const std::size_t n = j - i;
    if (n == 1) ++r.border_edges;
    if (n >= 3) ++r.nonmanifold_edges;
    if (n == 2 && e[i].forward == e[i + 1].forward) ++r.misoriented_edges;
    for (std::size_t k = i + 1; k < j; ++k) {
      tri_uf.unite(e[i].tri, e[k].tri);
      // the triangles around an edge form one fan at each of its ends
      corner_uf.unite(corner(e[i], false), corner(e[k], false));
      corner_uf.unite(corner(e[i], true), corner(e[k], true));
    }
  });
  for (std::uint32_t t = 0; t < nt; ++t)
    if (tri_uf.find(t) == t) ++r.components;

  // a vertex whose corners form more than one fan is pinched
  std::vector<std::uint32_t> first_fan(s.points.size(), UINT32_MAX);
  std::vector<char> pinched(s.points.size(), 0);
  for (std::uint32_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = s.triangles[t][k];
      const std::uint32_t fan = corner_uf.find(3 * t + k);
      if (first_fan[v] == UINT32_MAX)
        first_fan[v] = fan;
      else if (first_fan[v] != fan)
        pinched[v] = 1;
    }
  r.nonmanifold_vertices =
      static_cast<std::size_t>(std::count(pinched.begin(), pinched.end(), 1));

  r.self_intersections = detail::self_intersecting_pairs(s, degenerate).size();
  return r;
}

std::string SurfaceReport::describe() const {
  std::ostringstream os;
  if (triangles == 0) return "empty surface: no triangles";
  if (ok()) {
    os << "closed solid: " << plural(vertices, "vertex", "vertices") << ", "
       << plural(triangles, "triangle", "triangles") << ", "
       << plural(components, "component", "components") << ", volume " << volume
       << ", area " << area;
    return os.str();
  }
  std::vector<std::string> kinds, counts;
  if (border_edges) {
    kinds.push_back("open");
    counts.push_back(plural(border_edges, "border edge", "border edges"));
  }
  if (nonmanifold_edges || nonmanifold_vertices)
    kinds.push_back("non-manifold");
  if (nonmanifold_edges)
    counts.push_back(
        plural(nonmanifold_edges, "non-manifold edge", "non-manifold edges") +
        " (3+ triangles)");
  if (nonmanifold_vertices)
    counts.push_back(plural(nonmanifold_vertices, "non-manifold vertex",
                            "non-manifold vertices") +
                     " (pinched)");
  if (degenerate_triangles) {
    kinds.push_back("degenerate");
    counts.push_back(plural(degenerate_triangles, "degenerate triangle",
                            "degenerate triangles"));
  }
  if (self_intersections) {
    kinds.push_back("self-intersecting");
    counts.push_back(plural(self_intersections, "intersecting triangle pair",
                            "intersecting triangle pairs"));
  }
  if (misoriented_edges) {
    kinds.push_back("inconsistently oriented");
    counts.push_back(
        plural(misoriented_edges, "misoriented edge", "misoriented edges"));
  }
  for (std::size_t i = 0; i < kinds.size(); ++i)
    os << (i ? ", " : "") << kinds[i];
  os << " surface: ";
  for (std::size_t i = 0; i < counts.size(); ++i)
    os << (i ? ", " : "") << counts[i];
  os << " (" << plural(triangles, "triangle", "triangles") << ", "
     << plural(components, "component", "components") << ")";
  return os.str();
}

SurfaceReport require_solid(TriSurface& s, const std::string& name) {
  SurfaceReport r = check_solid(s);
  SurfaceReport orientable = r;
  orientable.misoriented_edges = 0;
  if (!orientable.ok()) throw TopologyError(name + ": " + r.describe());
  orient_outward(s, name);
  r.misoriented_edges = 0;
  r.volume = signed_volume(s);
  if (!(r.volume > 0))
    throw TopologyError(name + ": surface encloses no volume (" +
                        std::to_string(r.volume) + ")");
  return r;
}

}  // namespace tthex
