// tthex -- boundary nodes that slide on curved patches and along curved
// creases (SmoothOptions::curved_slide_angle): which nodes, and the
// projection that keeps each on its own initial faces or crease edges.
//
// A diced mesh's boundary is its tets' boundary triangles, each cut into 3
// coplanar quads. The nodes inside a triangle or on a straight tet edge slide
// exactly already (plane / line); a tet vertex on a curved patch does not,
// and it is the corner whose three hex edges run along the tet's edges, so
// its corner scaled Jacobian is fixed by the tet alone. Letting it slide on
// the triangles around it frees that corner, at the price of a boundary that
// is no longer the input's point set: the node stays on its initial faces,
// the quads spanned by it leave them by at most their sagitta, a fraction
// of the local edge length times the angle the surface turns by.
#include "hexmesh/smooth/smooth_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace tthex::smooth_detail {

namespace {

// The point of segment [a, b] nearest to p.
Point nearest_on_segment(const Point& p, const Point& a, const Point& b) {
  const Point d = b - a;
  const double l2 = d.squaredNorm();
  if (!(l2 > 0)) return a;
  return a + std::clamp((p - a).dot(d) / l2, 0.0, 1.0) * d;
}

// The point of triangle (a, b, c) nearest to p: the face's point when p's
// projection has non-negative barycentric coordinates, else the nearest
// point of an edge.
Point nearest_on_triangle(const Point& p, const Point& a, const Point& b,
                          const Point& c) {
  const Point n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0) {
    const Point q = p - ((p - a).dot(n) / n2) * n;
    const double wa = (b - q).cross(c - q).dot(n),
                 wb = (c - q).cross(a - q).dot(n),
                 wc = (a - q).cross(b - q).dot(n);
    if (wa >= 0 && wb >= 0 && wc >= 0) return q;
  }
  Point best = nearest_on_segment(p, a, b);
  for (const Point& r :
       {nearest_on_segment(p, b, c), nearest_on_segment(p, c, a)})
    if ((r - p).squaredNorm() < (best - p).squaredNorm()) best = r;
  return best;
}

struct Quad {
  NodeId a, c, b;  // the quad (v, a, c, b)
  Point n;         // unit normal
};

// The boundary quads at v as (v, a, c, b) with unit normals; false when one
// is degenerate.
bool quads_at(const HexMesh& m, NodeId v,
              const std::vector<std::array<NodeId, 4>>& faces,
              std::vector<Quad>& out) {
  const Point pv = m.point(v);
  for (const auto& f : faces) {
    const int at =
        static_cast<int>(std::find(f.begin(), f.end(), v) - f.begin());
    Quad q{f[(at + 1) % 4], f[(at + 2) % 4], f[(at + 3) % 4], {}};
    const Point n = (m.point(q.c) - pv).cross(m.point(q.b) - m.point(q.a));
    if (!(n.norm() > 0)) return false;
    q.n = n.normalized();
    out.push_back(q);
  }
  return true;
}

}  // namespace

void Engine::classify_curved(NodeId v,
                             const std::vector<std::array<NodeId, 4>>& faces) {
  const double cos_t =
      std::cos(opt_.curved_slide_angle * std::numbers::pi / 180);
  std::vector<Quad> qs;
  if (!quads_at(m_, v, faces, qs)) return;
  // every boundary edge at v lies on exactly two of the quads (a closed,
  // manifold boundary here); it is a crease where their normals turn by
  // more than the angle
  struct Edge {
    NodeId u;
    int f[2];
    int count;
  };
  std::vector<Edge> edges;
  for (int i = 0; i < static_cast<int>(qs.size()); ++i)
    for (NodeId u : {qs[i].a, qs[i].b}) {
      auto it = std::find_if(edges.begin(), edges.end(),
                             [&](const Edge& e) { return e.u == u; });
      if (it == edges.end())
        edges.push_back({u, {i, -1}, 1});
      else if (it->count++ < 2)
        it->f[1] = i;
    }
  std::vector<NodeId> crease;
  for (const Edge& e : edges) {
    if (e.count != 2) return;
    if (qs[e.f[0]].n.dot(qs[e.f[1]].n) < cos_t) crease.push_back(e.u);
  }
  const Point pv = m_.point(v);
  Curved k;
  k.first = static_cast<std::uint32_t>(ref_pts_.size());
  // a move by u tilts the faces v spans off a face of normal n by at most
  // |u . n|: within a face F' that is at most |u| sin(F, F'), along a crease
  // edge |u| |t . n|; the largest such factor sets the reach
  double tilt = 0;
  const auto set_reach = [&] {
    k.reach = tilt > 0 ? opt_.curved_slide_deviation * diag_ / tilt
                       : std::numeric_limits<double>::infinity();
  };
  if (crease.empty()) {
    Point mean = Point::Zero();
    for (const Quad& q : qs) mean += q.n;
    if (!(mean.norm() > 0)) return;
    mean.normalize();
    for (const Quad& q : qs)
      if (q.n.dot(mean) < cos_t) return;  // a cone's apex
    for (const Quad& p : qs)
      for (const Quad& q : qs) tilt = std::max(tilt, p.n.cross(q.n).norm());
    set_reach();
    ref_pts_.push_back(pv);
    for (const Quad& q : qs)
      for (NodeId u : {q.a, q.c, q.b}) ref_pts_.push_back(m_.point(u));
    k.count = static_cast<std::uint32_t>(qs.size());
    k.dir = mean;
    kind_[v.idx()] = Kind::surface;
  } else if (crease.size() == 2) {
    const Point p1 = m_.point(crease[0]), p2 = m_.point(crease[1]);
    // a smooth crease: its two edges at v turn by at most the angle
    if ((p1 - pv).normalized().dot((pv - p2).normalized()) < cos_t) return;
    for (const Point& t : {Point(p1 - pv), Point(p2 - pv)})
      for (const Quad& q : qs)
        tilt = std::max(tilt, std::abs(t.normalized().dot(q.n)));
    set_reach();
    ref_pts_.insert(ref_pts_.end(), {pv, p1, p2});
    k.dir = (p2 - p1).normalized();
    kind_[v.idx()] = Kind::curve;
  } else {
    return;  // a corner
  }
  cons_idx_[v.idx()] = static_cast<std::uint32_t>(curved_.size());
  curved_.push_back(k);
}

Point Engine::project_curved(NodeId v, const Point& q) const {
  const Curved& k = curved_[cons_idx_[v.idx()]];
  const Point p = nearest_curved(k, kind_[v.idx()] == Kind::curve, q);
  // back towards the start along the segment from it, which lies on the
  // same face / crease edge (each contains the start)
  const Point& p0 = ref_pts_[k.first];
  const double d = (p - p0).norm();
  return d > k.reach ? Point(p0 + (k.reach / d) * (p - p0)) : p;
}

Point Engine::nearest_curved(const Curved& k, bool curve,
                             const Point& q) const {
  const Point* r = ref_pts_.data() + k.first;
  if (curve) {
    const Point s1 = nearest_on_segment(q, r[0], r[1]),
                s2 = nearest_on_segment(q, r[0], r[2]);
    return (s1 - q).squaredNorm() <= (s2 - q).squaredNorm() ? s1 : s2;
  }
  Point best = r[0];
  double d2 = (best - q).squaredNorm();
  for (std::uint32_t i = 0; i < k.count; ++i) {
    const Point* t = r + 1 + 3 * i;  // a, c, b
    for (const Point& s : {nearest_on_triangle(q, r[0], t[0], t[1]),
                           nearest_on_triangle(q, r[0], t[1], t[2])})
      if (const double e2 = (s - q).squaredNorm(); e2 < d2) {
        best = s;
        d2 = e2;
      }
  }
  return best;
}

}  // namespace tthex::smooth_detail
