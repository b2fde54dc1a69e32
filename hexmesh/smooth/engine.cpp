// tthex -- smoothing engine: node classes (interior, exact plane, exact
// line, fixed, hanging), the guarded move, the colouring.
#include "core/hex_jacobian.h"
#include "core/predicates.h"
#include "core/reference_hex.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/quality/metrics.h"
#include "hexmesh/smooth/smooth_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tthex::smooth_detail {

namespace {

bool contains(const std::array<NodeId, 4>& f, NodeId v) {
  return std::find(f.begin(), f.end(), v) != f.end();
}

// True when d, the report's smallest det J of hex x, is so far above 0 that
// hex_geometry's summation of the same determinants is positive too. Both
// round their Jacobian columns with an error of a few ulps of the
// coordinates (M, the largest magnitude) and of the edges (L, the longest),
// so their determinants differ by under ~1e-14 (M + L) L^2; the margin here
// is 1e4 times that, and the hexes under it get the second summation.
bool clearly_positive(const HexPoints& x, double d) {
  double m = 0, l2 = 0;
  for (int a = 0; a < 8; ++a) m = std::max(m, x[a].cwiseAbs().maxCoeff());
  for (const auto& e : ref::kEdge)
    l2 = std::max(l2, (x[e[0]] - x[e[1]]).squaredNorm());
  const double l = std::sqrt(l2);
  return d > 1e-10 * (m + l) * l2;
}

}  // namespace

const CornerTables& corner_tables() {
  static const CornerTables t = [] {
    CornerTables r{};
    for (int a = 0; a < 8; ++a) {
      const auto& ca = ref::kCornerRst[a];
      for (int b = 0; b < 8; ++b) {
        const auto& cb = ref::kCornerRst[b];
        int diff = 0, axis = -1;
        for (int k = 0; k < 3; ++k)
          if (ca[k] != cb[k]) {
            ++diff;
            axis = k;
          }
        if (diff == 1) r.nbr[a][axis] = b;
        if (diff == 3) r.opp[a] = b;
      }
    }
    return r;
  }();
  return t;
}

Mat3 corner_matrix(const HexPoints& x, int a) {
  const CornerTables& t = corner_tables();
  Mat3 A;
  for (int k = 0; k < 3; ++k)
    A.col(k) = -ref::kCornerRst[a][k] * (x[t.nbr[a][k]] - x[a]);
  return A;
}

Mat3 centre_matrix(const HexPoints& x) {
  Mat3 A = Mat3::Zero();
  for (int b = 0; b < 8; ++b)
    for (int k = 0; k < 3; ++k) A.col(k) += ref::kCornerRst[b][k] * x[b];
  return A;
}

double shortest_edge_at(const HexMesh& m, NodeId u) {
  const CornerTables& t = corner_tables();
  double len = std::numeric_limits<double>::infinity();
  for (CellId c : m.cells_of(u)) {
    const auto& q = m.corners(c);
    for (int a = 0; a < 8; ++a)
      if (q[a] == u)
        for (int k = 0; k < 3; ++k)
          len = std::min(len, (m.point(q[t.nbr[a][k]]) - m.point(u)).norm());
  }
  return len;
}

Engine::Engine(HexMesh& m, const SmoothOptions& opt) : m_(m), opt_(opt) {
  Point lo = Point::Constant(std::numeric_limits<double>::infinity());
  Point hi = -lo;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.is_alive(NodeId(v))) {
      lo = lo.cwiseMin(m.point(NodeId(v)));
      hi = hi.cwiseMax(m.point(NodeId(v)));
    }
  diag_ = (hi - lo).norm();
  if (!(diag_ > 0)) diag_ = 1;
  classify();
  cell_ok_.assign(m.num_cell_slots(), 0);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c))) cell_ok_[c] = cell_valid(CellId(c));
}

Engine::Engine(HexMesh& m, const SmoothOptions& opt, Local) : m_(m), opt_(opt) {
  kind_.assign(m.num_node_slots(), Kind::fixed);
  cell_ok_.assign(m.num_cell_slots(), 0);
}

void Engine::unlocalize() {
  for (NodeId v : local_) kind_[v.idx()] = Kind::fixed;
  local_.clear();
  parents_.clear();
  depth_.clear();
  deps_.clear();
}

void Engine::localize(const std::vector<NodeId>& nodes,
                      std::vector<NodeId>& movable,
                      std::vector<CellId>& cells) {
  unlocalize();
  movable.clear();
  cells.clear();
  if (kind_.size() < m_.num_node_slots())
    kind_.resize(m_.num_node_slots(), Kind::fixed);
  if (cell_ok_.size() < m_.num_cell_slots())
    cell_ok_.resize(m_.num_cell_slots(), 0);
  for (NodeId v : nodes) {
    if (!m_.is_alive(v) || m_.cells_of(v).empty() ||
        kind_[v.idx()] != Kind::fixed)
      continue;  // dead, or given twice
    bool free = true;
    for (CellId c : m_.cells_of(v)) {
      const auto& q = m_.corners(c);
      if (std::find(q.begin(), q.end(), v) == q.end()) free = false;  // hangs
      for (int lf = 0; lf < 6 && free; ++lf)
        if (m_.is_boundary(half_face(c, lf)) &&
            contains(m_.face_corners(c, lf), v))
          free = false;
      if (!free) break;
    }
    if (!free) continue;
    kind_[v.idx()] = Kind::interior;
    local_.push_back(v);
    movable.push_back(v);
  }
  if (!local_dependents(movable) || !local_depths()) {
    unlocalize();  // a cycle of hanging nodes: move nothing
    movable.clear();
    return;
  }
  for (NodeId v : local_)
    for (CellId c : m_.cells_of(v)) cells.push_back(c);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (CellId c : cells) cell_ok_[c.idx()] = cell_valid(c);
}

// The optional nodes of the transition elements that a movable (or
// following) node is a corner of, whose parents it is: they follow it.
bool Engine::local_dependents(const std::vector<NodeId>& movable) {
  std::vector<NodeId> queue(movable.begin(), movable.end());
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const NodeId u = queue[i];
    for (CellId c : m_.cells_of(u)) {
      if (!m_.is_transition(c)) continue;
      const auto& q = m_.corners(c);
      if (std::find(q.begin(), q.end(), u) == q.end()) continue;
      for (int s = 8; s < ref::kSlots; ++s) {
        const NodeId h = m_.slot(c, s);
        if (!h.is_valid()) continue;
        const SlotParents p = slot_parents(q, s);
        if (std::find(p.node.begin(), p.node.begin() + p.count, u) ==
            p.node.begin() + p.count)
          continue;
        if (kind_[h.idx()] == Kind::interior) return false;  // cannot be
        auto& d = deps_[u.idx()];
        if (std::find(d.begin(), d.end(), h) == d.end()) d.push_back(h);
        if (parents_.try_emplace(h.idx(), p).second) {
          kind_[h.idx()] = Kind::hanging;
          local_.push_back(h);
          queue.push_back(h);
        }
      }
    }
  }
  for (auto& [v, d] : deps_) std::sort(d.begin(), d.end());
  return true;
}

// A hanging node's depth: 1 + its deepest hanging parent's (as classify());
// false when it does not settle (a cycle).
bool Engine::local_depths() {
  for (const auto& [u, p] : parents_) depth_[u] = 1;
  for (std::size_t round = 0; round <= parents_.size() + 1; ++round) {
    bool changed = false;
    for (const auto& [u, p] : parents_)
      for (int i = 0; i < p.count; ++i)
        if (auto it = depth_.find(p.node[i].idx());
            it != depth_.end() && depth_[u] < it->second + 1) {
          depth_[u] = it->second + 1;
          changed = true;
        }
    if (!changed) return true;
  }
  return false;
}

bool Engine::cell_valid(CellId c) const {
  // The quality report's own check of the corner hex: det J > 0 at the
  // centroid, the Gauss points and the 8 corners (DP > 0). The corners
  // matter: a hex whose hanging-node corner follows its parents is in no
  // objective, and a corner of it could fold with every Gauss point still
  // positive. The report judges a transition element by its corners too.
  const HexPoints x = m_.cell_points(c);
  double d = 0;
  if (!hex_valid_reported(x, &d)) return false;
  // and the element's own geometry: the octants of a transition element;
  // hex_geometry's summation of det J for a plain hex (near 0 it can differ
  // in sign from the report's, and a move that only one of them accepted
  // left one femur hex reported inverted)
  if (m_.is_transition(c)) return transition_min_detj(m_, c) > 0;
  return clearly_positive(x, d) || min_detj_centroid_gauss(x) > 0;
}

// The hexes with a hanging node of s.nodes[first..] as a corner.
bool Engine::dependents_above_floor(std::size_t first, const Scratch& s) const {
  if (!(dep_floor_ > -2)) return true;
  for (std::size_t i = first; i < s.nodes.size(); ++i)
    for (CellId c : m_.cells_of(s.nodes[i])) {
      if (std::find(m_.corners(c).begin(), m_.corners(c).end(), s.nodes[i]) ==
          m_.corners(c).end())
        continue;
      const HexPoints x = m_.cell_points(c);
      for (int a = 0; a < 8; ++a)
        if (sj_corner(corner_matrix(x, a), nullptr) < dep_floor_) return false;
    }
  return true;
}

const Constraint* Engine::constraint(NodeId v) const {
  const Kind k = kind_[v.idx()];
  if (k != Kind::plane && k != Kind::line) return nullptr;
  return &cons_[cons_idx_[v.idx()]];
}

bool Engine::direction_fixed(NodeId v, NodeId u) const {
  const Kind k = kind_[u.idx()];
  if (k == Kind::fixed) return true;
  if (k != Kind::line) return false;
  const Constraint& c = cons_[cons_idx_[u.idx()]];
  return collinear(c.p0, c.p1, m_.point(v));
}

std::size_t Engine::count(Kind k) const {
  return static_cast<std::size_t>(std::count(kind_.begin(), kind_.end(), k));
}

void Engine::classify() {
  const std::size_t n = m_.num_node_slots();
  kind_.assign(n, Kind::fixed);
  cons_idx_.assign(n, 0);
  // hanging nodes: every node in an optional slot of a live cell, with the
  // parents it follows (acyclic: a node whose every parent set leads back
  // to itself is refused, so roots() and the placement order terminate)
  const HangingNodes hn(m_);
  for (NodeId u : hn.nodes()) parents_[u.idx()] = hn.parents(u);
  for (const auto& [u, p] : parents_)
    for (int i = 0; i < p.count; ++i)
      deps_[p.node[i].idx()].push_back(NodeId(u));
  for (auto& [v, d] : deps_) std::sort(d.begin(), d.end());
  // a hanging node's depth: 1 + its deepest hanging parent's (placement
  // follows parents before children)
  for (bool changed = true; changed;) {
    changed = false;
    for (NodeId u : hn.nodes()) {
      const SlotParents& p = parents_.at(u.idx());
      std::uint32_t d = 1;
      for (int i = 0; i < p.count; ++i)
        if (auto it = depth_.find(p.node[i].idx()); it != depth_.end())
          d = std::max(d, it->second + 1);
      auto [it, fresh] = depth_.try_emplace(u.idx(), d);
      if (fresh || it->second < d) {
        it->second = d;
        changed = true;
      }
    }
  }

  std::vector<std::uint8_t> on_boundary(n, 0);
  for (std::size_t ci = 0; ci < m_.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m_.is_alive(c)) continue;
    for (int lf = 0; lf < 6; ++lf)
      if (m_.is_boundary(half_face(c, lf)))
        for (NodeId u : m_.face_corners(c, lf)) on_boundary[u.idx()] = 1;
  }
  for (std::size_t vi = 0; vi < n; ++vi) {
    const NodeId v(vi);
    if (!m_.is_alive(v) || m_.cells_of(v).empty()) continue;
    if (parents_.count(vi)) {
      kind_[vi] = Kind::hanging;
    } else if (!on_boundary[vi]) {
      kind_[vi] = Kind::interior;
    } else if (opt_.boundary_slide) {
      classify_boundary(v);
    }
  }
}

namespace {

// Three non-collinear points among pts (indices), or false.
bool base_triple(const std::vector<Point>& pts, std::array<Point, 3>& out) {
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (pts[i] == pts[0]) continue;
    for (std::size_t j = i + 1; j < pts.size(); ++j)
      if (!collinear(pts[0], pts[i], pts[j])) {
        out = {pts[0], pts[i], pts[j]};
        return true;
      }
  }
  return false;
}

bool coplanar_all(const std::array<Point, 3>& b, const std::vector<Point>& p) {
  for (const Point& q : p)
    if (orient3d(b[0], b[1], b[2], q) != 0) return false;
  return true;
}

}  // namespace

void Engine::classify_boundary(NodeId v) {
  std::vector<std::array<NodeId, 4>> faces;
  for (CellId c : m_.cells_of(v))
    for (int lf = 0; lf < 6; ++lf)
      if (m_.is_boundary(half_face(c, lf))) {
        const auto f = m_.face_corners(c, lf);
        if (contains(f, v)) faces.push_back(f);
      }
  if (faces.empty()) return;  // on the boundary only through a slot
  if (!classify_exact(v, faces) && opt_.curved_slide_angle > 0)
    classify_curved(v, faces);
}

bool Engine::classify_exact(NodeId v,
                            const std::vector<std::array<NodeId, 4>>& faces) {
  std::vector<Point> others, all;
  for (const auto& f : faces)
    for (NodeId u : f) {
      all.push_back(m_.point(u));
      if (u != v) others.push_back(m_.point(u));
    }
  std::array<Point, 3> b;
  if (base_triple(others, b) && coplanar_all(b, all)) {
    Constraint k;
    k.p0 = b[0];
    k.p1 = b[1];
    k.p2 = b[2];
    k.dir = (b[1] - b[0]).cross(b[2] - b[0]).normalized();
    kind_[v.idx()] = Kind::plane;
    cons_idx_[v.idx()] = static_cast<std::uint32_t>(cons_.size());
    cons_.push_back(k);
    return true;
  }
  // two exact planes meeting in a straight crease through v?
  std::vector<std::array<Point, 3>> groups;
  std::vector<int> group_of(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    std::vector<Point> fp;
    for (NodeId u : faces[i]) fp.push_back(m_.point(u));
    int g = -1;
    for (std::size_t j = 0; j < groups.size() && g < 0; ++j)
      if (coplanar_all(groups[j], fp)) g = static_cast<int>(j);
    if (g < 0) {
      std::array<Point, 3> fb;
      if (!base_triple(fp, fb) || !coplanar_all(fb, fp))
        return false;  // warped
      groups.push_back(fb);
      g = static_cast<int>(groups.size()) - 1;
    }
    if (groups.size() > 2) return false;
    group_of[i] = g;
  }
  if (groups.size() != 2) return false;
  // crease neighbours: edge (v,u) on faces of both groups
  std::vector<std::pair<NodeId, int>> edge_groups;  // (u, group mask)
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& f = faces[i];
    const int at =
        static_cast<int>(std::find(f.begin(), f.end(), v) - f.begin());
    for (int d : {1, 3}) {
      const NodeId u = f[(at + d) % 4];
      auto it = std::find_if(edge_groups.begin(), edge_groups.end(),
                             [&](const auto& e) { return e.first == u; });
      if (it == edge_groups.end())
        edge_groups.emplace_back(u, 1 << group_of[i]);
      else
        it->second |= 1 << group_of[i];
    }
  }
  std::vector<NodeId> crease;
  for (const auto& [u, mask] : edge_groups)
    if (mask == 3) crease.push_back(u);
  if (crease.size() != 2) return false;
  const Point a = m_.point(crease[0]), c = m_.point(crease[1]);
  if (!collinear(a, m_.point(v), c) || a == c) return false;
  Constraint k;
  k.p0 = a;
  k.p1 = c;
  k.p2 = a;
  k.dir = (c - a).normalized();
  kind_[v.idx()] = Kind::line;
  cons_idx_[v.idx()] = static_cast<std::uint32_t>(cons_.size());
  cons_.push_back(k);
  return true;
}

Point Engine::project_dir(NodeId v, const Point& d) const {
  const Kind k = kind_[v.idx()];
  if (k != Kind::plane && k != Kind::line && !curved(v)) return d;
  // a unit normal (plane, surface) or a unit direction (line, curve)
  const Point& u = curved(v) ? curved_[cons_idx_[v.idx()]].dir
                             : cons_[cons_idx_[v.idx()]].dir;
  if (k == Kind::plane || k == Kind::surface) return d - d.dot(u) * u;
  return d.dot(u) * u;
}

Point Engine::project_point(NodeId v, const Point& q) const {
  if (curved(v)) return project_curved(v, q);
  const Constraint* k = constraint(v);
  if (!k) return q;
  return k->p0 + project_dir(v, q - k->p0);
}

bool Engine::snap(const Constraint& k, bool plane, Point& q) const {
  auto argmax = [](const Point& d) {
    int a = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(d[i]) > std::abs(d[a])) a = i;
    return a;
  };
  if (plane) {
    const Point n = (k.p1 - k.p0).cross(k.p2 - k.p0);
    q -= ((q - k.p0).dot(n) / n.squaredNorm()) * n;
    const int ax = argmax(n), i = (ax + 1) % 3, j = (ax + 2) % 3;
    q[ax] =
        k.p0[ax] - (n[i] * (q[i] - k.p0[i]) + n[j] * (q[j] - k.p0[j])) / n[ax];
    if (orient3d(k.p0, k.p1, k.p2, q) == 0) return true;
    // the exact solution for q[ax] may be a neighbouring double
    const double base = q[ax];
    for (int step = 1; step <= 3; ++step)
      for (double dir : {1.0, -1.0}) {
        double z = base;
        for (int s = 0; s < step; ++s)
          z = std::nextafter(z, dir * std::numeric_limits<double>::infinity());
        Point r = q;
        r[ax] = z;
        if (orient3d(k.p0, k.p1, k.p2, r) == 0) {
          q = r;
          return true;
        }
      }
    if (opt_.boundary_tolerance > 0) {
      const double dist =
          std::abs((q - k.p0).dot(n)) / std::sqrt(n.squaredNorm());
      return dist <= opt_.boundary_tolerance * diag_;
    }
    return false;
  }
  const Point d = k.p1 - k.p0;
  const int ax = argmax(d);
  const double t = (q[ax] - k.p0[ax]) / d[ax];
  for (int i = 0; i < 3; ++i)
    if (i != ax) q[i] = k.p0[i] + t * d[i];
  if (collinear(k.p0, k.p1, q)) return true;
  const int i = (ax + 1) % 3, j = (ax + 2) % 3;
  for (int di = -2; di <= 2; ++di)
    for (int dj = -2; dj <= 2; ++dj) {
      Point r = q;
      for (int s = 0; s < std::abs(di); ++s)
        r[i] =
            std::nextafter(r[i], di * std::numeric_limits<double>::infinity());
      for (int s = 0; s < std::abs(dj); ++s)
        r[j] =
            std::nextafter(r[j], dj * std::numeric_limits<double>::infinity());
      if (collinear(k.p0, k.p1, r)) {
        q = r;
        return true;
      }
    }
  if (opt_.boundary_tolerance > 0) {
    const double dist = (q - k.p0).cross(d).norm() / d.norm();
    return dist <= opt_.boundary_tolerance * diag_;
  }
  return false;
}

void Engine::collect_deps(NodeId v, std::vector<NodeId>& out) const {
  if (deps_.empty()) return;
  const std::size_t first = out.size();
  auto it = deps_.find(v.idx());
  if (it == deps_.end()) return;
  for (NodeId d : it->second)
    if (std::find(out.begin() + static_cast<long>(first), out.end(), d) ==
        out.end())
      out.push_back(d);
  // deps of deps (a hanging node may be a corner of a coarser element)
  for (std::size_t i = first; i < out.size(); ++i) {
    auto jt = deps_.find(out[i].idx());
    if (jt == deps_.end()) continue;
    for (NodeId d : jt->second)
      if (std::find(out.begin() + static_cast<long>(first), out.end(), d) ==
          out.end())
        out.push_back(d);
  }
}

void Engine::roots(NodeId u, std::vector<NodeId>& out) const {
  auto it = parents_.find(u.idx());
  if (it == parents_.end()) {
    out.push_back(u);
    return;
  }
  // terminates: the parent graph is acyclic (classify())
  for (int i = 0; i < it->second.count; ++i) roots(it->second.node[i], out);
}

bool Engine::try_move(const NodeId* nodes, const Point* targets, int n,
                      Scratch& s, Counters& k) {
  s.nodes.clear();
  s.old.clear();
  s.cells.clear();
  ++k.tried;
  for (int i = 0; i < n; ++i) {
    const NodeId v = nodes[i];
    if (!movable(v)) continue;
    Point q = targets[i];
    if (!q.allFinite()) continue;
    const Kind kd = kind_[v.idx()];
    if (kd == Kind::plane || kd == Kind::line) {
      if (!snap(cons_[cons_idx_[v.idx()]], kd == Kind::plane, q)) {
        ++k.boundary_rejected;
        continue;
      }
    } else if (kd == Kind::surface || kd == Kind::curve) {
      // callers project their trials (project_point()); a point already
      // on the reference to rounding stays as evaluated
      const Point r = project_curved(v, q);
      const double tol = 1e-12 * diag_;
      if ((r - q).squaredNorm() > tol * tol) q = r;
    }
    if (q == m_.point(v)) continue;
    s.nodes.push_back(v);
    s.old.push_back(m_.point(v));
    m_.set_point(v, q);
  }
  if (s.nodes.empty()) return false;
  const std::size_t moved = s.nodes.size();
  // hanging nodes that follow (in dependency order)
  if (!deps_.empty()) {
    std::vector<NodeId> deps;
    for (std::size_t i = 0; i < moved; ++i) collect_deps(s.nodes[i], deps);
    // parents before children (the breadth-first order of collect_deps()
    // need not be one)
    std::stable_sort(deps.begin(), deps.end(), [this](NodeId a, NodeId b) {
      return depth_.at(a.idx()) < depth_.at(b.idx());
    });
    for (NodeId d : deps) {
      s.nodes.push_back(d);
      s.old.push_back(m_.point(d));
      m_.set_point(d, hanging_position(m_, parents_.at(d.idx())));
    }
  }
  for (NodeId v : s.nodes)
    for (CellId c : m_.cells_of(v)) s.cells.push_back(c);
  std::sort(s.cells.begin(), s.cells.end());
  s.cells.erase(std::unique(s.cells.begin(), s.cells.end()), s.cells.end());
  s.ok.resize(s.cells.size());
  bool good = true;
  for (std::size_t i = 0; i < s.cells.size() && good; ++i) {
    s.ok[i] = cell_valid(s.cells[i]);
    if (cell_ok_[s.cells[i].idx()] && !s.ok[i]) good = false;
  }
  if (good && s.nodes.size() > moved) good = dependents_above_floor(moved, s);
  if (!good) {
    for (std::size_t i = s.nodes.size(); i-- > 0;)
      m_.set_point(s.nodes[i], s.old[i]);
    ++k.reverted;
    return false;
  }
  for (std::size_t i = 0; i < s.cells.size(); ++i)
    cell_ok_[s.cells[i].idx()] = s.ok[i];
  if (!corner_w_ok_.empty())
    for (CellId c : s.cells) corner_w_ok_[c.idx()] = 0;
  ++k.accepted;
  return true;
}

std::vector<std::vector<NodeId>> Engine::colour() const {
  const std::size_t n = m_.num_node_slots();
  std::vector<std::uint32_t> col(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> stamp;
  std::vector<std::vector<NodeId>> out;
  std::vector<NodeId> deps, rs;
  std::vector<CellId> cells;
  for (std::size_t vi = 0; vi < n; ++vi) {
    const NodeId v(vi);
    if (!movable(v)) continue;
    cells.assign(m_.cells_of(v).begin(), m_.cells_of(v).end());
    deps.clear();
    collect_deps(v, deps);
    for (NodeId d : deps)
      for (CellId c : m_.cells_of(d)) cells.push_back(c);
    for (CellId c : cells)
      for (int sl = 0; sl < ref::kSlots; ++sl) {
        const NodeId u = m_.slot(c, sl);
        if (!u.is_valid()) continue;
        rs.clear();
        if (kind_[u.idx()] == Kind::hanging)
          roots(u, rs);
        else
          rs.push_back(u);
        for (NodeId r : rs) {
          const std::uint32_t k = col[r.idx()];
          if (k == std::numeric_limits<std::uint32_t>::max()) continue;
          if (k >= stamp.size()) stamp.resize(k + 1, 0);
          stamp[k] = static_cast<std::uint32_t>(vi + 1);
        }
        if (sl == 7 && !m_.is_transition(c)) break;
      }
    std::uint32_t k = 0;
    while (k < stamp.size() && stamp[k] == vi + 1) ++k;
    col[vi] = k;
    if (k >= out.size()) out.resize(k + 1);
    out[k].push_back(v);
  }
  return out;
}

}  // namespace tthex::smooth_detail
