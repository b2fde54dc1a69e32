// tthex -- tet-mesh validation (exact orientation, faces, fans, components,
// duplicates) and repair.
#include "tetmesh/validate.h"

#include "core/error.h"
#include "core/predicates.h"
#include "core/union_find.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace tthex {

namespace {

// Outward faces of a positive tet (a,b,c,d), and the local edges.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

bool repeated(const TetCorners& c) {
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (c[i] == c[j]) return true;
  return false;
}

double normalized_volume(const Point& a, const Point& b, const Point& c,
                         const Point& d) {
  const Point p[4] = {a, b, c, d};
  double l2 = 0;
  for (const auto& e : kEdge) l2 += (p[e[0]] - p[e[1]]).squaredNorm();
  const double lrms = std::sqrt(l2 / 6.0);
  if (!(lrms > 0)) return 0;
  return 6.0 * std::sqrt(2.0) * std::fabs(tet_volume(a, b, c, d)) /
         (lrms * lrms * lrms);
}

struct FaceRec {
  std::array<std::uint32_t, 3> key;
  std::uint32_t tet;
  std::uint8_t local;
  bool operator<(const FaceRec& o) const {  // plain integer compares
    if (key[0] != o.key[0]) return key[0] < o.key[0];
    if (key[1] != o.key[1]) return key[1] < o.key[1];
    if (key[2] != o.key[2]) return key[2] < o.key[2];
    return tet < o.tet;
  }
};

// Faces (with 3 distinct nodes) of the tets with live[t], sorted by key.
std::vector<FaceRec> sorted_faces(const TetMesh& m,
                                  const std::vector<std::uint8_t>& live) {
  std::vector<FaceRec> f;
  f.reserve(4 * m.num_tets());
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    if (!live[t]) continue;
    const TetCorners& c = m.tet(TetId(t));
    for (std::uint8_t lf = 0; lf < 4; ++lf) {
      std::array<std::uint32_t, 3> k = {
          c[kFace[lf][0]].idx(), c[kFace[lf][1]].idx(), c[kFace[lf][2]].idx()};
      std::sort(k.begin(), k.end());
      if (k[0] == k[1] || k[1] == k[2]) continue;
      f.push_back({k, static_cast<std::uint32_t>(t), lf});
    }
  }
  std::sort(f.begin(), f.end());
  return f;
}

int slot_of(const TetCorners& c, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    if (c[i].idx() == v) return i;
  return -1;
}

int local_edge(const TetCorners& c, std::uint32_t x, std::uint32_t y) {
  const int a = slot_of(c, x), b = slot_of(c, y);
  for (int e = 0; e < 6; ++e)
    if ((kEdge[e][0] == a && kEdge[e][1] == b) ||
        (kEdge[e][0] == b && kEdge[e][1] == a))
      return e;
  return -1;
}

// Pairs (i, j) with j < i the earliest node within tol of i's cluster.
std::vector<std::pair<NodeId, NodeId>> duplicates(
    const TetMesh& m, const std::vector<std::uint8_t>& finite, double rel) {
  std::vector<std::pair<NodeId, NodeId>> out;
  const std::size_t n = m.num_nodes();
  Point lo = Point::Constant(std::numeric_limits<double>::infinity());
  Point hi = -lo;
  for (std::size_t v = 0; v < n; ++v)
    if (finite[v]) {
      lo = lo.cwiseMin(m.point(NodeId(v)));
      hi = hi.cwiseMax(m.point(NodeId(v)));
    }
  if (!(lo[0] <= hi[0])) return out;
  const double tol = rel * (hi - lo).norm();
  const double h = tol > 0 ? tol : 1.0;
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return std::hash<std::int64_t>{}(k.x * 73856093LL ^ k.y * 19349663LL ^
                                       k.z * 83492791LL);
    }
  };
  std::unordered_map<Key, std::vector<std::uint32_t>, Hash> grid;
  grid.reserve(n);
  std::vector<std::uint32_t> rep(n);
  auto cell = [&](double x, double l) {
    const double c = std::floor((x - l) / h);
    return static_cast<std::int64_t>(std::clamp(c, -4.0e18, 4.0e18));
  };
  for (std::size_t v = 0; v < n; ++v) {
    rep[v] = static_cast<std::uint32_t>(v);
    if (!finite[v]) continue;
    const Point& p = m.point(NodeId(v));
    const Key k{cell(p[0], lo[0]), cell(p[1], lo[1]), cell(p[2], lo[2])};
    std::uint32_t best = static_cast<std::uint32_t>(v);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k.x + dx, k.y + dy, k.z + dz});
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second)
            if ((m.point(NodeId(j)) - p).norm() <= tol)
              best = std::min(best, rep[j]);
        }
    if (best != v) {
      rep[v] = best;
      out.emplace_back(NodeId(v), NodeId(best));
    }
    grid[k].push_back(static_cast<std::uint32_t>(v));
  }
  return out;
}

// The file's ids when known, else the position in file order counted from
// 1 (docs/formats.md, "Numbering").
std::string tet_name(TetId t, const TetCheckOptions& o) {
  if (o.tet_ids && t.idx() < o.tet_ids->size())
    return std::to_string((*o.tet_ids)[t.idx()]);
  return std::to_string(t.idx() + 1);
}
std::string node_name(NodeId v, const TetCheckOptions& o) {
  if (o.node_ids && v.idx() < o.node_ids->size())
    return std::to_string((*o.node_ids)[v.idx()]);
  return std::to_string(v.idx() + 1);
}

template <class T, class F>
void list(std::string& s, const std::vector<T>& v, const char* what,
          const char* kind, std::size_t max_ids, F name) {
  if (v.empty()) return;
  if (!s.empty()) s += "; ";
  s += std::to_string(v.size()) + " " + what + " (" + kind + " ";
  for (std::size_t i = 0; i < v.size() && i < max_ids; ++i)
    s += (i ? ", " : "") + name(v[i]);
  if (v.size() > max_ids) s += ", ...";
  s += ")";
}

}  // namespace

bool TetProblems::ok() const {
  return bad_corner.empty() && non_finite.empty() && inverted.empty() &&
         zero_volume.empty() && slivers.empty() && duplicate_nodes.empty() &&
         unused_nodes.empty() && !unrepairable();
}

bool TetProblems::unrepairable() const {
  return !bad_corner.empty() || !non_finite.empty() ||
         !overshared_faces.empty() || !nonmanifold_nodes.empty() ||
         !nonmanifold_edges.empty() || components > 1;
}

std::string TetProblems::refusal(std::string_view repair,
                                 const TetCheckOptions& o) const {
  return describe(o) +
         (unrepairable() ? "" : " (" + std::string(repair) + " fixes this)");
}

std::string TetProblems::describe(const TetCheckOptions& o,
                                  std::size_t max_ids) const {
  std::string s;
  auto tn = [&](TetId t) { return tet_name(t, o); };
  auto nn = [&](NodeId v) { return node_name(v, o); };
  list(s, bad_corner, "tets naming missing nodes", "ids", max_ids, tn);
  list(s, non_finite, "nodes with non-finite coordinates", "ids", max_ids, nn);
  list(s, inverted, "inverted tets", "ids", max_ids, tn);
  list(s, zero_volume, "zero-volume tets", "ids", max_ids, tn);
  list(s, slivers, "sliver tets", "ids", max_ids, tn);
  list(s, duplicate_nodes, "duplicate nodes", "node = earlier node", max_ids,
       [&](const std::pair<NodeId, NodeId>& p) {
         return nn(p.first) + " = " + nn(p.second);
       });
  list(s, unused_nodes, "unused nodes", "ids", max_ids, nn);
  list(s, overshared_faces, "faces in more than 2 tets", "nodes", max_ids,
       [&](const std::array<NodeId, 3>& f) {
         return nn(f[0]) + " " + nn(f[1]) + " " + nn(f[2]);
       });
  list(s, nonmanifold_nodes, "non-manifold nodes", "ids", max_ids, nn);
  list(s, nonmanifold_edges, "non-manifold edges", "nodes", max_ids,
       [&](const std::array<NodeId, 2>& e) {
         return nn(e[0]) + "-" + nn(e[1]);
       });
  if (components > 1) {
    if (!s.empty()) s += "; ";
    s += "mesh is disconnected (" + std::to_string(components) +
         " face-connected parts)";
  }
  return s.empty() ? "ok" : s;
}

namespace {

// check_tet_mesh()'s steps, in its order.

// Non-finite nodes, corners naming no node, zero-volume, inverted and
// sliver tets, unused nodes; finite[v] and live[t] (a tet whose corners
// are all finite nodes) for the steps after.
void check_nodes_and_tets(const TetMesh& m, const TetCheckOptions& opt,
                          TetProblems& r, std::vector<std::uint8_t>& finite,
                          std::vector<std::uint8_t>& live) {
  const std::size_t n = m.num_nodes(), nt = m.num_tets();
  std::vector<std::uint8_t> used(n, 0);
  finite.assign(n, 1);
  live.assign(nt, 1);
  for (std::size_t v = 0; v < n; ++v)
    if (!m.point(NodeId(v)).allFinite()) {
      finite[v] = 0;
      r.non_finite.emplace_back(v);
    }
  r.min_normalized_volume = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < nt; ++t) {
    const TetCorners& c = m.tet(TetId(t));
    bool good = true;
    for (NodeId v : c)
      if (!v.is_valid() || v.idx() >= n) good = false;
    if (!good) {
      r.bad_corner.emplace_back(t);
      live[t] = 0;
      continue;
    }
    for (NodeId v : c) used[v.idx()] = 1;
    for (NodeId v : c)
      if (!finite[v.idx()]) good = false;
    if (!good) {
      live[t] = 0;
      continue;
    }
    if (repeated(c)) {
      r.zero_volume.emplace_back(t);
      continue;
    }
    const Point &a = m.point(c[0]), &b = m.point(c[1]), &cc = m.point(c[2]),
                &d = m.point(c[3]);
    const int o = orient3d(a, b, cc, d);
    if (o == 0) {
      r.zero_volume.emplace_back(t);
      r.min_normalized_volume = 0;
      continue;
    }
    if (o < 0) r.inverted.emplace_back(t);
    const double q = normalized_volume(a, b, cc, d);
    r.min_normalized_volume = std::min(r.min_normalized_volume, q);
    if (q < opt.sliver_threshold) r.slivers.emplace_back(t);
  }
  if (!std::isfinite(r.min_normalized_volume)) r.min_normalized_volume = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (!used[v]) r.unused_nodes.emplace_back(v);
}

// The face-connected parts and the fans around nodes and edges: tets that
// share a face are united, and so are their corners and edges on it.
struct Fans {
  UnionFind comp, node_fan, edge_fan;
  explicit Fans(std::size_t nt)
      : comp(nt), node_fan(4 * nt), edge_fan(6 * nt) {}
};

// Boundary, interior and overshared faces; unites across every face.
void link_faces(const TetMesh& m, const std::vector<std::uint8_t>& live,
                TetProblems& r, Fans& fans) {
  const std::vector<FaceRec> f = sorted_faces(m, live);
  for (std::size_t i = 0; i < f.size();) {
    std::size_t j = i;
    while (j < f.size() && f[j].key == f[i].key) ++j;
    const std::size_t k = j - i;
    if (k == 1) ++r.boundary_faces;
    if (k == 2) ++r.interior_faces;
    if (k > 2)
      r.overshared_faces.push_back(
          {NodeId(f[i].key[0]), NodeId(f[i].key[1]), NodeId(f[i].key[2])});
    for (std::size_t a = i + 1; a < j; ++a) fans.comp.unite(f[i].tet, f[a].tet);
    if (k == 2) {
      const std::uint32_t t1 = f[i].tet, t2 = f[i + 1].tet;
      const TetCorners &c1 = m.tet(TetId(t1)), &c2 = m.tet(TetId(t2));
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t v = f[i].key[static_cast<std::size_t>(a)];
        fans.node_fan.unite(
            4 * t1 + static_cast<std::uint32_t>(slot_of(c1, v)),
            4 * t2 + static_cast<std::uint32_t>(slot_of(c2, v)));
        const std::uint32_t w = f[i].key[static_cast<std::size_t>((a + 1) % 3)];
        fans.edge_fan.unite(
            6 * t1 + static_cast<std::uint32_t>(local_edge(c1, v, w)),
            6 * t2 + static_cast<std::uint32_t>(local_edge(c2, v, w)));
      }
    }
    i = j;
  }
}

void count_components(const std::vector<std::uint8_t>& live, UnionFind& comp,
                      TetProblems& r) {
  const std::size_t nt = live.size();
  std::vector<std::uint8_t> root(nt, 0);
  for (std::size_t t = 0; t < nt; ++t)
    if (live[t] && !root[comp.find(static_cast<std::uint32_t>(t))]) {
      root[comp.find(static_cast<std::uint32_t>(t))] = 1;
      ++r.components;
    }
}

// Nodes and edges whose tets form more than one fan.
void nonmanifold_fans(const TetMesh& m, const std::vector<std::uint8_t>& live,
                      Fans& fans, TetProblems& r) {
  const std::size_t nt = m.num_tets();
  // fans: (node, fan root) and (edge, fan root) pairs, counted per key
  std::vector<std::pair<std::uint32_t, std::uint32_t>> nf;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> ef;
  nf.reserve(4 * nt);
  ef.reserve(6 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    if (!live[t]) continue;
    const TetCorners& c = m.tet(TetId(t));
    for (int a = 0; a < 4; ++a)
      if (slot_of(c, c[a].idx()) == a)
        nf.emplace_back(c[a].idx(),
                        fans.node_fan.find(static_cast<std::uint32_t>(4 * t) +
                                           static_cast<std::uint32_t>(a)));
    for (int e = 0; e < 6; ++e) {
      std::uint32_t x = c[kEdge[e][0]].idx(), y = c[kEdge[e][1]].idx();
      if (x == y || local_edge(c, x, y) != e) continue;
      if (x > y) std::swap(x, y);
      ef.emplace_back((std::uint64_t{x} << 32) | y,
                      fans.edge_fan.find(static_cast<std::uint32_t>(6 * t) +
                                         static_cast<std::uint32_t>(e)));
    }
  }
  std::sort(nf.begin(), nf.end());
  nf.erase(std::unique(nf.begin(), nf.end()), nf.end());
  for (std::size_t i = 1; i < nf.size(); ++i)
    if (nf[i].first == nf[i - 1].first &&
        (r.nonmanifold_nodes.empty() ||
         r.nonmanifold_nodes.back().idx() != nf[i].first))
      r.nonmanifold_nodes.emplace_back(nf[i].first);
  std::sort(ef.begin(), ef.end());
  ef.erase(std::unique(ef.begin(), ef.end()), ef.end());
  std::uint64_t last = ~std::uint64_t{0};
  for (std::size_t i = 1; i < ef.size(); ++i)
    if (ef[i].first == ef[i - 1].first && ef[i].first != last) {
      last = ef[i].first;
      r.nonmanifold_edges.push_back(
          {NodeId(static_cast<std::uint32_t>(last >> 32)),
           NodeId(static_cast<std::uint32_t>(last & 0xffffffffu))});
    }
}

}  // namespace

bool has_flat_tets(const TetMesh& m, double threshold) {
  for (std::size_t t = 0; t < m.num_tets(); ++t) {
    const TetCorners& c = m.tet(TetId(t));
    if (repeated(c)) return true;
    const Point &a = m.point(c[0]), &b = m.point(c[1]), &cc = m.point(c[2]),
                &d = m.point(c[3]);
    if (orient3d(a, b, cc, d) == 0 ||
        normalized_volume(a, b, cc, d) < threshold)
      return true;
  }
  return false;
}

TetProblems check_tet_mesh(const TetMesh& m, const TetCheckOptions& opt) {
  TetProblems r;
  std::vector<std::uint8_t> finite, live;
  check_nodes_and_tets(m, opt, r, finite, live);
  r.duplicate_nodes = duplicates(m, finite, opt.merge_tolerance);
  Fans fans(m.num_tets());
  link_faces(m, live, r, fans);
  count_components(live, fans.comp, r);
  nonmanifold_fans(m, live, fans, r);
  return r;
}

namespace {

// Can flat or sliver tet t be removed without opening a hole? Its outward
// face areas split into two sides of its plane; one side must lie entirely on
// the boundary (boundary[lf]).
bool removable(const TetMesh& m, TetId t, const std::array<bool, 4>& boundary) {
  const TetCorners& c = m.tet(t);
  if (repeated(c)) return true;
  Point area[4];
  int big = 0;
  for (int lf = 0; lf < 4; ++lf) {
    const Point& a = m.point(c[kFace[lf][0]]);
    const Point& b = m.point(c[kFace[lf][1]]);
    const Point& d = m.point(c[kFace[lf][2]]);
    area[lf] = (b - a).cross(d - a);
    if (area[lf].squaredNorm() > area[big].squaredNorm()) big = lf;
  }
  const double eps = 1e-12 * area[big].squaredNorm();
  bool up_bnd = true, down_bnd = true;
  for (int lf = 0; lf < 4; ++lf) {
    const double s = area[lf].dot(area[big]);
    if (std::fabs(s) <= eps) continue;
    if (s > 0 && !boundary[static_cast<std::size_t>(lf)]) up_bnd = false;
    if (s < 0 && !boundary[static_cast<std::size_t>(lf)]) down_bnd = false;
  }
  return up_bnd || down_bnd;
}

// repair_tet_mesh()'s steps, in its order.

// 1. merge duplicate nodes into the earliest node of their cluster, and
// 2. flip inverted tets: a working copy with the same nodes.
TetMesh merge_and_flip(const TetMesh& m, const TetProblems& before,
                       TetRepairReport& rep) {
  const std::size_t n = m.num_nodes(), nt = m.num_tets();
  std::vector<std::uint32_t> to(n);
  std::iota(to.begin(), to.end(), std::uint32_t{0});
  for (const auto& [v, w] : before.duplicate_nodes) to[v.idx()] = w.idx();
  rep.merged_nodes = before.duplicate_nodes.size();
  TetMesh w;  // working copy: same nodes, remapped and flipped tets
  w.reserve(n, nt);
  for (const Point& p : m.points()) w.add_node(p);
  for (std::size_t t = 0; t < nt; ++t) {
    TetCorners c = m.tet(TetId(t));
    for (NodeId& v : c) v = NodeId(to[v.idx()]);
    // 2. flip inverted tets
    if (!repeated(c) && orient3d(w.point(c[0]), w.point(c[1]), w.point(c[2]),
                                 w.point(c[3])) < 0) {
      std::swap(c[1], c[2]);
      ++rep.flipped;
    }
    w.add_tet(c, m.material(TetId(t)));
  }
  return w;
}

// One pass of step 3 over the live tets: removes those flat or sliver tets
// whose removal opens no hole, none next to a tet removed in the same pass.
// Returns whether it removed any.
bool removal_pass(const TetMesh& w, const TetCheckOptions& opt,
                  std::vector<std::uint8_t>& live, TetRepairReport& rep) {
  const std::size_t nt = w.num_tets();
  const std::vector<FaceRec> f = sorted_faces(w, live);
  std::vector<std::array<bool, 4>> bnd(nt, {false, false, false, false});
  std::vector<std::uint8_t> touched(nt, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adj;
  for (std::size_t i = 0; i < f.size();) {
    std::size_t j = i;
    while (j < f.size() && f[j].key == f[i].key) ++j;
    if (j - i == 1) bnd[f[i].tet][f[i].local] = true;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = i; b < j; ++b)
        if (a != b) adj.emplace_back(f[a].tet, f[b].tet);
    i = j;
  }
  std::sort(adj.begin(), adj.end());
  bool changed = false;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!live[t] || touched[t]) continue;
    const TetCorners& c = w.tet(TetId(t));
    bool bad = repeated(c);
    if (!bad) {
      const Point &a = w.point(c[0]), &b = w.point(c[1]), &cc = w.point(c[2]),
                  &d = w.point(c[3]);
      bad = orient3d(a, b, cc, d) == 0 ||
            normalized_volume(a, b, cc, d) < opt.sliver_threshold;
    }
    if (!bad || !removable(w, TetId(t), bnd[t])) continue;
    live[t] = 0;
    rep.removed.emplace_back(t);
    changed = true;
    auto it = std::lower_bound(
        adj.begin(), adj.end(),
        std::make_pair(static_cast<std::uint32_t>(t), std::uint32_t{0}));
    for (; it != adj.end() && it->first == t; ++it) touched[it->second] = 1;
  }
  return changed;
}

// 4. compact: keep live tets in order, drop unused nodes
TetMesh compact(const TetMesh& w, const std::vector<std::uint8_t>& live,
                std::size_t merged_nodes, TetRepairReport& rep) {
  const std::size_t n = w.num_nodes(), nt = w.num_tets();
  std::vector<std::uint32_t> nid(n, 0xffffffffu);
  for (std::size_t t = 0; t < nt; ++t)
    if (live[t])
      for (NodeId v : w.tet(TetId(t))) nid[v.idx()] = 0;
  TetMesh out;
  for (std::size_t v = 0; v < n; ++v)
    if (nid[v] == 0) {
      nid[v] = static_cast<std::uint32_t>(out.num_nodes());
      out.add_node(w.point(NodeId(v)));
      rep.new_to_old_node.push_back(static_cast<std::uint32_t>(v));
    }
  rep.dropped_nodes = n - out.num_nodes() - merged_nodes;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!live[t]) continue;
    TetCorners c = w.tet(TetId(t));
    for (NodeId& v : c) v = NodeId(nid[v.idx()]);
    out.add_tet(c, w.material(TetId(t)));
    rep.new_to_old_tet.push_back(static_cast<std::uint32_t>(t));
  }
  return out;
}

// 5. what is left must be valid (reported with the input's ids)
void require_repaired(const TetMesh& out, const TetCheckOptions& opt,
                      const TetRepairReport& rep) {
  std::vector<std::int64_t> tid, vid;
  TetCheckOptions o2 = opt;
  for (std::uint32_t t : rep.new_to_old_tet)
    tid.push_back(opt.tet_ids && t < opt.tet_ids->size() ? (*opt.tet_ids)[t]
                                                         : t);
  for (std::uint32_t v : rep.new_to_old_node)
    vid.push_back(opt.node_ids && v < opt.node_ids->size() ? (*opt.node_ids)[v]
                                                           : v);
  o2.tet_ids = &tid;
  o2.node_ids = &vid;
  TetProblems after = check_tet_mesh(out, o2);
  if (opt.keep_slivers) after.slivers.clear();
  if (!after.ok() || out.num_tets() == 0)
    throw TopologyError(
        "tet mesh cannot be repaired: " +
        (out.num_tets() ? after.describe(o2) : std::string("no tets left")));
}

}  // namespace

TetRepairReport repair_tet_mesh(TetMesh& m, const TetCheckOptions& opt) {
  TetRepairReport rep;
  const TetProblems before = check_tet_mesh(m, opt);
  if (!before.bad_corner.empty() || !before.non_finite.empty())
    throw TopologyError("tet mesh cannot be repaired: " + before.describe(opt));
  const TetMesh w = merge_and_flip(m, before, rep);
  // 3. remove flat tets and slivers whose removal opens no hole
  std::vector<std::uint8_t> live(m.num_tets(), 1);
  for (int pass = 0; pass < 64; ++pass)
    if (!removal_pass(w, opt, live, rep)) break;
  rep.removed_tets = rep.removed.size();
  TetMesh out = compact(w, live, rep.merged_nodes, rep);
  out.material_names() = m.material_names();
  require_repaired(out, opt, rep);
  m = std::move(out);
  return rep;
}

std::string TetRepairReport::describe() const {
  return std::to_string(flipped) + " inverted tets flipped, " +
         std::to_string(merged_nodes) + " duplicate nodes merged, " +
         std::to_string(dropped_nodes) + " unused nodes dropped, " +
         std::to_string(removed_tets) + " flat or sliver tets removed";
}

void require_valid_tet_mesh(const TetMesh& m, const std::string& name,
                            const TetCheckOptions& opt) {
  const TetProblems p = check_tet_mesh(m, opt);
  if (!p.ok()) throw TopologyError(name + ": " + p.describe(opt));
}

}  // namespace tthex
