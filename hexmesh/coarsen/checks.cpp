// tthex -- the coarsener's candidate checks (thesis 4.6-4.7: edge check,
// element on a boundary edge, dimple, boundary plane; the wedge test).
#include "hexmesh/coarsen/coarsen_detail.h"

namespace tthex {

int Coarsener::Impl::free_face_count(CellId c) const {
  int n = 0;
  for (int lf = 0; lf < 6; ++lf) n += m.is_boundary(half_face(c, lf));
  return n;
}

// 4.6: the node lies on a geometric edge (or has too few elements).
std::string Coarsener::Impl::edge_check(NodeId v) {
  auto cells = m.cells_of(v);
  if (cells.size() <= 2) return "edge-check: 2 or fewer elements";
  for (CellId c : cells) {
    // (2) an element edge where two free faces meet, through v
    for (int f1 = 0; f1 < 6; ++f1) {
      if (!m.is_boundary(half_face(c, f1))) continue;
      for (int f2 = f1 + 1; f2 < 6; ++f2) {
        if (f2 == ref::kOppositeFace[f1] || !m.is_boundary(half_face(c, f2)))
          continue;
        // the common edge of faces f1 and f2
        int e0 = -1, e1 = -1;
        for (int k : ref::kFace[f1])
          if (face_has(f2, k)) (e0 < 0 ? e0 : e1) = k;
        const auto& q = m.corners(c);
        const int e = ref::edge_of(e0, e1);
        if (q[e0] == v || q[e1] == v || m.slot(c, 8 + e) == v)
          return "edge-check: on an element edge between two free faces";
      }
    }
  }
  // (3) normals of the free faces around v
  const auto faces = surf.faces_at(v);
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (std::size_t j = i + 1; j < faces.size(); ++j)
      if (face_normal(m, faces[i]).dot(face_normal(m, faces[j])) < cos_edge)
        return "edge-check: free-face normals differ by more than " +
               std::to_string(static_cast<int>(opt.edge_angle_deg)) + " deg";
  return "";
}

// 4.7.1: the element is part of a boundary edge.
bool Coarsener::Impl::element_on_edge(CellId c) {
  for (int f1 = 0; f1 < 6; ++f1) {
    const HalfFaceId h = half_face(c, f1);
    if (!m.is_boundary(h)) continue;
    for (int f2 = 0; f2 < 6; ++f2)
      if (f2 != f1 && f2 != ref::kOppositeFace[f1] &&
          m.is_boundary(half_face(c, f2)))
        return true;  // two free faces sharing an element edge
    const Point n = face_normal(m, h);
    for (HalfFaceId g : surf.neighbours(h))
      if (n.dot(face_normal(m, g)) < cos_edge) return true;
  }
  return false;
}

// 4.7.5 and the exact-boundary rule.
Stage Coarsener::Impl::dimple(const Plan& p) {
  const bool sa = free_face_count(p.a) > 0, sb = free_face_count(p.b) > 0;
  bool shared_on_surface = false;
  for (NodeId s : p.shared) shared_on_surface |= surf.on_surface(s);
  if (shared_on_surface && (sa != sb || (!sa && !sb))) return kDimple;
  for (const auto& [v, target] : p.moves) {
    if (!surf.on_surface(v)) continue;
    if (!on_plane_of_star(v, target)) return kBoundaryPlane;
  }
  return kNone;
}

// All boundary polygons around v exactly coplanar, and target on that
// plane (to a few ulps: a midpoint is rounded). The plane's three points
// are chosen from the points in lexicographic order, so that the answer
// does not depend on the order the surface lists its faces in.
bool Coarsener::Impl::on_plane_of_star(NodeId v, const Point& target) {
  std::vector<Point>& pts = star_pts_;
  pts.clear();
  for (HalfFaceId h : surf.faces_at(v))
    for (NodeId n : surf.polygon(h)) pts.push_back(m.point(n));
  if (pts.size() < 3) return false;
  std::sort(pts.begin(), pts.end(), [](const Point& x, const Point& y) {
    return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end());
  });
  const Point& p0 = pts.front();
  const Point& p1 = pts.back();
  if (p0 == p1) return false;
  // the first point furthest from the line p0 p1
  std::size_t i2 = 0;
  double far = -1;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = (p1 - p0).cross(pts[i] - p0).squaredNorm();
    if (d > far) {
      far = d;
      i2 = i;
    }
  }
  if (collinear(p0, p1, pts[i2])) return false;
  for (const Point& q : pts)
    if (orient3d(p0, p1, pts[i2], q) != 0) return false;
  if (orient3d(p0, p1, pts[i2], target) == 0) return true;
  const Point n = (p1 - p0).cross(pts[i2] - p0).normalized();
  const double scale = std::max(
      {p0.cwiseAbs().maxCoeff(), target.cwiseAbs().maxCoeff(), 1e-300});
  return std::abs(n.dot(target - p0)) <= 8e-16 * scale;
}

// det J <= 0 at a corner whose two adjacent faces are nearly coplanar.
bool Coarsener::Impl::is_wedge(const HexPoints& x) {
  const HexJacobian jac(x);
  auto normal = [&x](int f) {
    const auto& q = ref::kFace[f];
    const Point n = (x[q[2]] - x[q[0]]).cross(x[q[3]] - x[q[1]]);
    const double l = n.norm();
    return l > 0 ? Point(n / l) : Point(Point::Zero());
  };
  for (int k = 0; k < 8; ++k) {
    const auto& c = ref::kCornerRst[k];
    if (jac.det(c[0], c[1], c[2]) > 0) continue;
    int fs[3], n = 0;
    for (int f = 0; f < 6; ++f)
      if (face_has(f, k)) fs[n++] = f;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (normal(fs[i]).dot(normal(fs[j])) >= cos_wedge) return true;
  }
  return false;
}

}  // namespace tthex
