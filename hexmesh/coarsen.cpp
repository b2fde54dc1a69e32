#include "hexmesh/coarsen.h"

#include "core/error.h"
#include "core/predicates.h"
#include "hexmesh/quality.h"
#include "hexmesh/transition.h"
#include "surface/boundary_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <unordered_map>

namespace tthex {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

//! Corner of the reference hex across corner k along axis ax (0=r,1=s,2=t).
constexpr int partner_slow(int k, int ax) {
  auto c = ref::kCornerRst[k];
  c[ax] = -c[ax];
  for (int a = 0; a < 8; ++a)
    if (ref::kCornerRst[a] == c) return a;
  return -1;
}
constexpr auto kPartner = [] {
  std::array<std::array<int, 3>, 8> t{};
  for (int k = 0; k < 8; ++k)
    for (int ax = 0; ax < 3; ++ax) t[k][ax] = partner_slow(k, ax);
  return t;
}();
inline int partner(int k, int ax) { return kPartner[k][ax]; }

bool face_has(int f, int k) {
  for (int x : ref::kFace[f])
    if (x == k) return true;
  return false;
}

int local_index(const HexCorners& c, NodeId v) {
  for (int a = 0; a < 8; ++a)
    if (c[a] == v) return a;
  return -1;
}

// How far a pair got; the furthest refusal is reported.
enum Stage {
  kNone = 0,
  kElementEdge,
  kMaterial,
  kFaceMatch,
  kBinaryGrading,
  kBoundaryMismatch,
  kDimple,
  kBoundaryPlane,
  kGrading,
  kBoundarySurface,
  kDistorted,
  kInverted,
  kWedge,
};
const char* stage_name(Stage s) {
  switch (s) {
    case kElementEdge: return "element-edge";
    case kMaterial: return "material";
    case kFaceMatch: return "face-match";
    case kBinaryGrading: return "binary-grading";
    case kBoundaryMismatch: return "boundary-mismatch";
    case kDimple: return "dimple";
    case kBoundaryPlane: return "boundary-plane";
    case kGrading: return "grading";
    case kBoundarySurface: return "boundary-surface";
    case kDistorted: return "verification: distorted";
    case kInverted: return "verification: inverted";
    case kWedge: return "verification: wedge";
    default: return "no-pair";
  }
}

// A list of distinct ids (cells or nodes) in order of first insertion, with
// a small open hash set (emptied by a stamp) instead of a linear search per
// insertion.
template <class IdT>
class IdList {
 public:
  void clear() {
    items_.clear();
    if (++stamp_ == 0) {  // wrapped: forget every old stamp
      stamp_of_.fill(0);
      stamp_ = 1;
    }
  }
  //! Appends d unless it is there already; returns whether it was appended.
  bool insert(IdT d) {
    if (items_.size() >= kMaxHashed) {  // too full for the table: search
      if (std::find(items_.begin(), items_.end(), d) != items_.end())
        return false;
      items_.push_back(d);
      return true;
    }
    std::uint32_t h = (d.idx() * 2654435761u) >> 24;  // 8 bits
    while (stamp_of_[h] == stamp_) {
      if (key_[h] == d) return false;
      h = (h + 1) & 255;
    }
    stamp_of_[h] = stamp_;
    key_[h] = d;
    pos_[h] = static_cast<std::uint32_t>(items_.size());
    items_.push_back(d);
    return true;
  }
  //! The position of d in the list (it must be there).
  [[nodiscard]] std::size_t index_of(IdT d) const {
    if (items_.size() > kMaxHashed)
      return static_cast<std::size_t>(
          std::find(items_.begin(), items_.end(), d) - items_.begin());
    std::uint32_t h = (d.idx() * 2654435761u) >> 24;
    while (key_[h] != d) h = (h + 1) & 255;
    return pos_[h];
  }
  [[nodiscard]] const std::vector<IdT>& items() const { return items_; }
  [[nodiscard]] std::size_t size() const { return items_.size(); }

 private:
  static constexpr std::size_t kMaxHashed = 160;  // of 256 slots
  std::vector<IdT> items_;
  std::array<std::uint32_t, 256> stamp_of_{};
  std::array<IdT, 256> key_{};
  std::array<std::uint32_t, 256> pos_{};
  std::uint32_t stamp_ = 0;
};
using CellList = IdList<CellId>;

struct Plan {
  double parent_sj = 0;  // scaled Jacobian of the parent's corner hex
  double estimate = 0;   // worst scaled Jacobian of parent and reshaped cells
  CellId a, b;
  int fa = -1, fb = -1;
  HexCorners corners{};
  std::array<NodeId, 18> extra{};  // slots 8..25
  std::vector<NodeId> shared;      // nodes of the shared face (moved ones)
  std::vector<std::pair<NodeId, Point>> moves;
  std::size_t rank = 0;  // position in the thesis-order-by-parent ranking
  // preverify's state: the cells the moves reshape, which of their corners
  // takes which move (-1: none), and the first pv_next of them evaluated
  // (points with the moves, scaled Jacobians), for apply() to reuse
  std::vector<CellId> pv_cells;
  std::vector<std::array<std::int8_t, 8>> pv_sub;
  std::vector<HexPoints> pv_pts;
  std::vector<double> pv_sj;
  std::size_t pv_next = 0;
  bool cascade = false;
  bool out = false;  // refused or tried
  [[nodiscard]] bool preverified() const { return pv_next == pv_cells.size(); }
  // An upper bound of the worst quality the merge would leave: the estimate
  // so far, or +inf when a move can cascade (it reshapes cells beyond those
  // judged, either way)
  [[nodiscard]] double bound() const {
    return cascade ? std::numeric_limits<double>::infinity() : estimate;
  }
};

}  // namespace

struct Coarsener::Impl {
  HexMesh& m;
  CoarsenOptions opt;
  BoundarySurface surf;
  double cos_edge, cos_wedge;
  // Scratch reused by every attempt (no per-attempt heap allocation once
  // warm); each is owned by one function below.
  std::vector<CellId> cells_;                        // run()
  std::vector<std::pair<CellId, bool>> on_edge_;     // run()
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;  // run()
  std::vector<Plan> plans_;                          // run(): first n_plans_
  std::vector<std::size_t> order_;                   // run(): candidates
  std::vector<CellId> touched_;                      // run() <-> apply()
  CellList seen_;                                    // preverify_begin()
  std::vector<HexPoints> ck_pts_;                    // apply(): check_'s
  std::vector<double> ck_sj_, ck_dj_;                // apply()
  std::vector<HexPoints> miss_pts_;                  // apply()
  std::vector<std::size_t> miss_at_;                 // apply()
  std::vector<double> miss_sj_;                      // apply()
  std::vector<HalfFaceId> partners_;                 // apply()
  std::vector<NodeId> bnodes_, moved_;               // apply()
  std::vector<CellId> users_;                        // apply()
  CellList check_;                                   // apply()
  std::vector<CellId> rc_cells_;                     // recentre()
  std::vector<Point> star_pts_;                      // on_plane_of_star()
  IdList<NodeId> ring_;                              // prefetch_neighbourhood()

  Impl(HexMesh& mesh, const CoarsenOptions& o)
      : m(mesh), opt(o), surf(mesh),
        cos_edge(std::cos(o.edge_angle_deg * kDeg)),
        cos_wedge(std::cos(o.wedge_angle_deg * kDeg)) {}

  [[nodiscard]] int free_face_count(CellId c) const {
    int n = 0;
    for (int lf = 0; lf < 6; ++lf) n += m.is_boundary(half_face(c, lf));
    return n;
  }

  // 4.6: the node lies on a geometric edge (or has too few elements).
  std::string edge_check(NodeId v) {
    auto cells = m.cells_of(v);
    if (cells.size() <= 2) return "edge-check: 2 or fewer elements";
    for (CellId c : cells) {
      // (2) an element edge where two free faces meet, through v
      for (int f1 = 0; f1 < 6; ++f1) {
        if (!m.is_boundary(half_face(c, f1))) continue;
        for (int f2 = f1 + 1; f2 < 6; ++f2) {
          if (f2 == ref::kOppositeFace[f1] ||
              !m.is_boundary(half_face(c, f2)))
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
        if (face_normal(m, faces[i]).dot(face_normal(m, faces[j])) <
            cos_edge)
          return "edge-check: free-face normals differ by more than " +
                 std::to_string(static_cast<int>(opt.edge_angle_deg)) +
                 " deg";
    return "";
  }

  // 4.7.1: the element is part of a boundary edge.
  bool element_on_edge(CellId c) {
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

  // Builds the parent of a and b across a's face fa (conforming).
  Stage plan(CellId a, int fa, Plan& p) {
    const HalfFaceId hb = m.opposite(half_face(a, fa));
    p.shared.clear();
    p.moves.clear();
    p.a = a;
    p.b = cell_of(hb);
    p.fa = fa;
    p.fb = local_face(hb);
    const CellId b = p.b;
    const HexCorners& ca = m.corners(a);
    const HexCorners& cb = m.corners(b);
    const int ax = fa / 2, bx = p.fb / 2;
    const int oa = ref::kOppositeFace[fa];
    const int ob = ref::kOppositeFace[p.fb];
    if (m.slot(a, 20 + fa).is_valid() || m.slot(b, 20 + p.fb).is_valid())
      return kBinaryGrading;  // the shared face's centre would be inside
    std::array<int, 8> jb{};  // a's near corner k -> b's local index of it
    p.extra.fill(NodeId());
    for (int k : ref::kFace[fa]) {
      const NodeId s = ca[k];
      const int j = local_index(cb, s);
      if (j < 0) return kFaceMatch;
      jb[k] = j;
      const int kf = partner(k, ax), jf = partner(j, bx);
      p.corners[kf] = ca[kf];
      p.corners[k] = cb[jf];
      // 4.7.4: no midedge node on the edges perpendicular to the shared face
      if (m.slot(a, 8 + ref::edge_of(k, kf)).is_valid() ||
          m.slot(b, 8 + ref::edge_of(j, jf)).is_valid())
        return kBinaryGrading;
      p.extra[ref::edge_of(k, kf)] = s;
      p.shared.push_back(s);
    }
    // No staggered edges: a new parent edge (x, y) with midedge s must not
    // overlap another element's edge (s, z) whose midedge is x or y (two
    // coarse edges offset by one fine edge). The transition elements stay
    // conforming, but hanging-node constraints would depend on each other in
    // a loop, so no solver deck with equations could be written.
    for (int k : ref::kFace[fa]) {
      const int kf = partner(k, ax);
      const NodeId s = ca[k], x = p.corners[k], y = p.corners[kf];
      for (CellId e : m.cells_of(s)) {
        // only a transition element has midedge nodes
        if (e == a || e == b || !m.is_transition(e)) continue;
        const int ks = local_index(m.corners(e), s);
        if (ks < 0) continue;
        for (int ed = 0; ed < 12; ++ed) {
          if (ref::kEdge[ed][0] != ks && ref::kEdge[ed][1] != ks) continue;
          const NodeId mid = m.slot(e, 8 + ed);
          if (mid.is_valid() && (mid == x || mid == y)) return kGrading;
        }
      }
    }
    // far-side edges and midface carry over from a; near side from b
    for (int e = 0; e < 12; ++e) {
      const int k1 = ref::kEdge[e][0], k2 = ref::kEdge[e][1];
      if (face_has(oa, k1) && face_has(oa, k2)) p.extra[e] = m.slot(a, 8 + e);
      if (face_has(fa, k1) && face_has(fa, k2)) {
        const int eb = ref::edge_of(partner(jb[k1], bx), partner(jb[k2], bx));
        p.extra[e] = m.slot(b, 8 + eb);
      }
    }
    p.extra[20 + oa - 8] = m.slot(a, 20 + oa);
    p.extra[20 + fa - 8] = m.slot(b, 20 + ob);
    // side faces
    for (int lf = 0; lf < 6; ++lf) {
      if (lf == fa || lf == oa) continue;
      int k1 = -1, k2 = -1;
      for (int k : ref::kFace[fa])
        if (face_has(lf, k)) (k1 < 0 ? k1 : k2) = k;
      const NodeId na = m.slot(a, 8 + ref::edge_of(k1, k2));
      const NodeId nb = m.slot(b, 8 + ref::edge_of(jb[k1], jb[k2]));
      if (na.is_valid() && nb.is_valid() && na != nb) return kGrading;
      const NodeId n = na.is_valid() ? na : nb;
      if (m.slot(a, 20 + lf).is_valid()) return kGrading;
      // b's side face through the same shared edge
      for (int g = 0; g < 6; ++g)
        if (g != p.fb && face_has(g, jb[k1]) && face_has(g, jb[k2]) &&
            m.slot(b, 20 + g).is_valid())
          return kGrading;
      // a side face that is half boundary cannot be represented
      int gb = -1;
      for (int g = 0; g < 6; ++g)
        if (g != p.fb && face_has(g, jb[k1]) && face_has(g, jb[k2])) gb = g;
      if (m.is_boundary(half_face(a, lf)) != m.is_boundary(half_face(b, gb)))
        return kBoundaryMismatch;
      if (n.is_valid()) {
        p.extra[20 + lf - 8] = n;
        p.shared.push_back(n);
        // a midface node needs all 4 midedge nodes of its face
        for (int e : ref::kFaceEdge[lf])
          if (!p.extra[e].is_valid()) return kGrading;
      }
    }
    if (opt.shift) {
      for (int k : ref::kFace[fa]) {
        const int kf = partner(k, ax);
        p.moves.emplace_back(
            ca[k], slot_position(m, p.corners, 8 + ref::edge_of(k, kf)));
      }
      for (int lf = 0; lf < 6; ++lf) {
        const NodeId n = p.extra[20 + lf - 8];
        if (lf == fa || lf == oa || !n.is_valid()) continue;
        p.moves.emplace_back(n, slot_position(m, p.corners, 20 + lf));
      }
    }
    return kNone;
  }

  // 4.7.5 and the exact-boundary rule.
  Stage dimple(const Plan& p) {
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
  bool on_plane_of_star(NodeId v, const Point& target) {
    std::vector<Point>& pts = star_pts_;
    pts.clear();
    for (HalfFaceId h : surf.faces_at(v))
      for (NodeId n : surf.polygon(h)) pts.push_back(m.point(n));
    if (pts.size() < 3) return false;
    std::sort(pts.begin(), pts.end(), [](const Point& x, const Point& y) {
      return std::lexicographical_compare(x.begin(), x.end(), y.begin(),
                                          y.end());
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
    const double scale = std::max({p0.cwiseAbs().maxCoeff(),
                                   target.cwiseAbs().maxCoeff(), 1e-300});
    return std::abs(n.dot(target - p0)) <= 8e-16 * scale;
  }

  // Verification of the neighbours that the plan's moves reshape, without
  // editing the mesh: most refusals happen here, cheaply. The worst scaled
  // Jacobian among them (and the parent's) is an estimate of the final one;
  // apply() verifies again with the cascade and the octants. Lazily, a batch
  // at a time: preverify_begin() finds the cells, preverify_step() judges
  // the next batch and lowers the estimate; the estimate so far bounds the
  // final worst quality from above (p.bound()), unless a move can cascade.
  void preverify_begin(Plan& p) {
    p.estimate = p.parent_sj;
    p.pv_next = 0;
    p.out = false;
    // the cells around the moved nodes, in order of first appearance; their
    // corners and then their points are requested from memory all at once
    // (on a big mesh they are far apart, and each one a cache miss)
    seen_.clear();
    for (const auto& [v, x] : p.moves) {
      (void)x;
      for (CellId d : m.cells_of(v))
        if (d != p.a && d != p.b && seen_.insert(d))
          __builtin_prefetch(m.corners(d).data());
    }
    const std::vector<CellId>& seen = seen_.items();
    p.pv_cells.assign(seen.begin(), seen.end());
    p.pv_sub.assign(seen.size(), {-1, -1, -1, -1, -1, -1, -1, -1});
    p.pv_pts.resize(seen.size());
    p.pv_sj.resize(seen.size());
    // A moved node that is a transition element's corner moves that
    // element's hanging nodes too (recentre()): cells beyond those seen here
    // change, and those seen here may change again, either way.
    p.cascade = false;
    for (std::size_t j = 0; j < p.moves.size(); ++j) {
      const NodeId v = p.moves[j].first;
      for (CellId d : m.cells_of(v)) {
        if (d == p.a || d == p.b) continue;
        const int k = local_index(m.corners(d), v);
        if (k < 0) continue;
        p.pv_sub[seen_.index_of(d)][k] = static_cast<std::int8_t>(j);
        if (opt.shift && m.is_transition(d)) p.cascade = true;
      }
    }
    for (CellId d : seen)
      for (NodeId u : m.corners(d)) __builtin_prefetch(m.point(u).data());
  }

  // Judges the next kBatch cells (their scaled Jacobians computed at once,
  // vectorized, then judged in order as one by one).
  Stage preverify_step(Plan& p) {
    constexpr std::size_t kBatch = 8;
    const std::size_t i0 = p.pv_next;
    const std::size_t i1 = std::min(p.pv_cells.size(), i0 + kBatch);
    for (std::size_t i = i0; i < i1; ++i) {
      HexPoints& pts = p.pv_pts[i];
      pts = m.cell_points(p.pv_cells[i]);
      const auto& sub = p.pv_sub[i];
      for (int k = 0; k < 8; ++k)
        if (sub[k] >= 0) pts[k] = p.moves[sub[k]].second;
    }
    hex_scaled_jacobians(std::span(p.pv_pts).subspan(i0, i1 - i0),
                         std::span(p.pv_sj).subspan(i0, i1 - i0));
    p.pv_next = i1;
    for (std::size_t i = i0; i < i1; ++i) {
      // scaled Jacobian first: when it is positive every corner det J is,
      // and the wedge test (det J <= 0 at a corner) cannot fire
      const double sj = p.pv_sj[i];
      if (!(sj > 0) && is_wedge(p.pv_pts[i])) return kWedge;
      if (!(sj > opt.min_scaled_jacobian)) return kDistorted;
      // (det J at the Gauss points is checked by apply(), for survivors)
      p.estimate = std::min(p.estimate, sj);
    }
    return kNone;
  }

  // Without a cascade, apply() refuses a plan whose move takes a node away
  // from its place as another element's hanging node (hanging_in_place()),
  // unless the node is removed (it is no other element's corner); found
  // here without the edit. With a cascade, apply() decides.
  bool moves_keep_hanging_nodes(const Plan& p) {
    if (p.cascade) return true;
    for (const auto& [v, x] : p.moves) {
      bool corner = false;  // of an element other than a and b: it stays
      for (CellId d : m.cells_of(v))
        if (d != p.a && d != p.b && local_index(m.corners(d), v) >= 0) {
          corner = true;
          break;
        }
      if (corner && !hanging_in_place(v, x, p.a, p.b)) return false;
    }
    return true;
  }

  // Whether preverify_step(p) computed hex_scaled_jacobian(x) of cell c.
  static bool preverified(const Plan& p, CellId c, const HexPoints& x,
                          double& sj) {
    for (std::size_t i = 0; i < p.pv_next; ++i)
      if (p.pv_cells[i] == c &&
          std::memcmp(p.pv_pts[i].data(), x.data(), sizeof x) == 0) {
        sj = p.pv_sj[i];
        return true;
      }
    return false;
  }

  // surf.update(m, cells), skipped when it has nothing to remove or add (it
  // would change nothing); `changed` is set when the surface was updated.
  bool surf_update(const std::vector<CellId>& cells, bool& changed) {
    for (CellId c : cells)
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId h = half_face(c, lf);
        if (surf.has_face(h) || (m.is_alive(c) && m.is_boundary(h))) {
          changed = true;
          return surf.update(m, cells);
        }
      }
    return true;
  }

  // Applies the plan inside an edit. Returns the failing stage or kNone and
  // the quality; the caller commits or rolls back. surf_changed: whether the
  // boundary surface was updated (else it is exactly as before).
  Stage apply(const Plan& p, std::vector<CellId>& touched, double& parent_sj,
              double& min_sj, bool& surf_changed) {
    const CellId a = p.a, b = p.b;
    surf_changed = false;
    // faces linked to a or b (other than each other) must stay linked
    std::vector<HalfFaceId>& partners = partners_;
    partners.clear();
    for (CellId c : {a, b})
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId h = half_face(c, lf);
        if (const NcFace* nc = m.nc_face(h)) {
          for (int i = 0; i < nc->count; ++i) partners.push_back(nc->slaves[i]);
        } else if (m.opposite(h).is_valid() && cell_of(m.opposite(h)) != a &&
                   cell_of(m.opposite(h)) != b) {
          partners.push_back(m.opposite(h));
        }
      }
    std::vector<NodeId>& bnodes = bnodes_;
    bnodes.clear();
    for (int s = 0; s < 26; ++s)
      if (m.slot(b, s).is_valid()) bnodes.push_back(m.slot(b, s));
    m.set_corners(a, p.corners);
    for (int s = 8; s < 26; ++s) m.set_slot(a, s, p.extra[s - 8]);
    m.remove_cell(b);
    for (NodeId v : bnodes) m.replace_incident(v, b, a);
    std::vector<NodeId>& moved = moved_;
    moved.clear();
    for (const auto& [v, x] : p.moves) {
      m.set_point(v, x);
      moved.push_back(v);
    }
    // C6: nodes that are no element's corner any more are removed
    touched = {a, b};
    for (int s = 8; s < 26; ++s) {
      const NodeId v = m.slot(a, s);
      if (!v.is_valid()) continue;
      bool corner = false;
      for (CellId d : m.cells_of(v))
        if (local_index(m.corners(d), v) >= 0) corner = true;
      if (corner) continue;
      std::vector<CellId>& users = users_;
      users.assign(m.cells_of(v).begin(), m.cells_of(v).end());
      for (CellId d : users) {
        for (int k = 8; k < 26; ++k)
          if (m.slot(d, k) == v) m.set_slot(d, k, NodeId());
        m.remove_incident(v, d);
        if (std::find(touched.begin(), touched.end(), d) == touched.end())
          touched.push_back(d);
      }
      m.remove_node(v);
    }
    m.relink_cells(touched);
    for (HalfFaceId h : partners)
      if (m.is_boundary(h)) return kGrading;
    // every graded face around keeps a legal 2- or 4-way pattern
    for (CellId d : touched)
      if (m.is_alive(d))
        for (int lf = 0; lf < 6; ++lf)
          if (m.is_master(half_face(d, lf)) && !m.legal_master_pattern(d, lf))
            return kGrading;
    for (CellId d : touched) {
      if (!m.is_alive(d)) continue;
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId h = half_face(d, lf);
        const HalfFaceId o = m.opposite(h);
        // conforming faces carry the same optional nodes on both sides
        if (o.is_valid() && !m.is_master(o) && !m.is_slave(h)) {
          const CellId e = cell_of(o);
          for (int i = 0; i < 4; ++i) {
            const auto qh = m.face_corners(h);
            const int k1 = local_index(m.corners(d), qh[i]);
            const int k2 = local_index(m.corners(d), qh[(i + 1) % 4]);
            const int l1 = local_index(m.corners(e), qh[i]);
            const int l2 = local_index(m.corners(e), qh[(i + 1) % 4]);
            if (m.slot(d, 8 + ref::edge_of(k1, k2)) !=
                m.slot(e, 8 + ref::edge_of(l1, l2)))
              return kGrading;
          }
          if (m.slot(d, 20 + lf) != m.slot(e, 20 + local_face(o)))
            return kGrading;
        }
      }
    }
    // every other cell on a parent edge carries its midedge node
    for (int e = 0; e < 12; ++e) {
      const NodeId n1 = p.corners[ref::kEdge[e][0]];
      const NodeId n2 = p.corners[ref::kEdge[e][1]];
      const NodeId mid = m.slot(a, 8 + e);
      for (CellId d : m.cells_of(n1)) {
        if (d == a) continue;
        const int k1 = local_index(m.corners(d), n1);
        const int k2 = local_index(m.corners(d), n2);
        if (k1 < 0 || k2 < 0) continue;
        const int ed = ref::edge_of(k1, k2);
        if (ed >= 0 && m.slot(d, 8 + ed) != mid) return kGrading;
      }
    }
    if (!surf_update(touched, surf_changed)) return kBoundarySurface;
    // A moved node may be a corner of an older parent: keep that parent's
    // hanging nodes on its straight edges / face centres (a cascade).
    if (opt.shift && !recentre(moved)) return kBoundaryPlane;
    for (NodeId v : moved)
      if (!hanging_in_place(v)) return kGrading;
    // 4.7.7: verification of the parent and of every neighbour whose shape
    // changed: those around a moved node, and those whose optional nodes
    // changed (their piecewise geometry). The others are as they were.
    check_.clear();
    check_.insert(a);
    for (NodeId v : moved)
      for (CellId d : m.cells_of(v)) check_.insert(d);
    for (CellId d : touched)
      if (m.is_alive(d)) check_.insert(d);
    const std::vector<CellId>& check = check_.items();
    min_sj = 1;
    parent_sj = 1;
    // the corner hexes' scaled Jacobians: preverify()'s where it had the
    // cell with bit-identical points, the others computed at once
    const std::size_t nc = check.size();
    ck_pts_.resize(nc);
    ck_sj_.resize(nc);
    miss_pts_.clear();
    miss_at_.clear();
    for (std::size_t i = 0; i < nc; ++i) {
      ck_pts_[i] = m.cell_points(check[i]);
      if (!preverified(p, check[i], ck_pts_[i], ck_sj_[i])) {
        miss_pts_.push_back(ck_pts_[i]);
        miss_at_.push_back(i);
      }
    }
    miss_sj_.resize(miss_pts_.size());
    hex_scaled_jacobians(miss_pts_, miss_sj_);
    for (std::size_t k = 0; k < miss_at_.size(); ++k)
      ck_sj_[miss_at_[k]] = miss_sj_[k];
    // judged in order, cell by cell; det J at the centroid and Gauss points
    // in batches (vectorized), computed a batch ahead of its use
    constexpr std::size_t kBatch = 8;
    ck_dj_.resize(nc);
    for (std::size_t i = 0; i < nc; ++i) {
      if (i % kBatch == 0) {
        const std::size_t len = std::min(kBatch, nc - i);
        hex_min_detj_centroid_gauss(std::span(ck_pts_).subspan(i, len),
                                    std::span(ck_dj_).subspan(i, len));
      }
      // the corner hex (thesis) and, for a transition element, each of its
      // octants, which a solver integrates separately
      const CellId d = check[i];
      const HexPoints& x = ck_pts_[i];
      const double sj = ck_sj_[i];
      if (!(sj > 0) && is_wedge(x)) return kWedge;  // see preverify()
      if (!(sj > opt.min_scaled_jacobian)) return kDistorted;
      double dj = ck_dj_[i];
      if (m.is_transition(d)) dj = std::min(dj, transition_min_detj(m, d));
      if (!(dj > 0)) return kInverted;
      min_sj = std::min(min_sj, sj);
      if (d == a) parent_sj = sj;
    }
    return kNone;
  }

  // Re-centres the hanging nodes of transition elements having a moved node
  // as a corner; appends what moved. False when a boundary node would leave
  // its plane or the cascade does not settle.
  bool recentre(std::vector<NodeId>& moved) {
    for (std::size_t w = 0; w < moved.size(); ++w) {
      if (moved.size() > 256) return false;
      const NodeId v = moved[w];
      std::vector<CellId>& cells = rc_cells_;
      cells.assign(m.cells_of(v).begin(), m.cells_of(v).end());
      for (CellId d : cells) {
        if (!m.is_transition(d)) continue;
        const int k = local_index(m.corners(d), v);
        if (k < 0) continue;
        auto place = [&](NodeId n, const Point& x) {
          if (m.point(n) == x) return true;
          if (surf.on_surface(n) && !on_plane_of_star(n, x)) return false;
          m.set_point(n, x);
          moved.push_back(n);
          return true;
        };
        for (int e = 0; e < 12; ++e) {
          const NodeId n = m.slot(d, 8 + e);
          if (!n.is_valid() || (ref::kEdge[e][0] != k && ref::kEdge[e][1] != k))
            continue;
          if (!place(n, slot_position(m, m.corners(d), 8 + e))) return false;
        }
        for (int f = 0; f < 6; ++f) {
          const NodeId n = m.slot(d, 20 + f);
          if (!n.is_valid() || !face_has(f, k)) continue;
          if (!place(n, slot_position(m, m.corners(d), 20 + f))) return false;
        }
      }
    }
    return true;
  }

  // Every element that has v as a hanging (optional) node still has it at
  // its edge's midpoint / face's centre.
  bool hanging_in_place(NodeId v) {
    return hanging_in_place(v, m.point(v), CellId(), CellId());
  }
  // The same with v at x, the elements skip1 and skip2 left out.
  bool hanging_in_place(NodeId v, const Point& x, CellId skip1,
                        CellId skip2) {
    for (CellId d : m.cells_of(v)) {
      if (d == skip1 || d == skip2) continue;
      const HexCorners& q = m.corners(d);
      for (int s = 8; s < 26; ++s) {
        if (m.slot(d, s) != v) continue;
        const SlotParents ps = slot_parents(q, s);
        const Point want = hanging_position(m, ps);
        // the edge's length / the face's diagonal (kFace corners 0 and 2)
        const double len =
            (m.point(ps.node[0]) - m.point(ps.node[ps.count == 2 ? 1 : 2])).norm();
        if ((x - want).norm() > 1e-12 * len) return false;
      }
    }
    return true;
  }

  // det J <= 0 at a corner whose two adjacent faces are nearly coplanar.
  bool is_wedge(const HexPoints& x) {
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
          if (normal(fs[i]).dot(normal(fs[j])) >= cos_wedge)
            return true;
    }
    return false;
  }

  // An attempt reads the cells around the node, their nodes, and those
  // nodes' cells and points: on a big mesh each a cache miss, one after the
  // other. Requesting them level by level lets the misses overlap. (Hints
  // only: nothing here changes a result.)
  void prefetch_neighbourhood(const std::vector<CellId>& cells) {
    for (CellId c : cells) m.prefetch_cell(c);
    // the cells' nodes, each once (at most 160: the hashed part of the list)
    ring_.clear();
    for (CellId c : cells)
      for (NodeId u : m.corners(c)) {
        if (ring_.size() >= 160) break;
        if (!ring_.insert(u)) continue;  // seen
        m.prefetch_incidence(u);
        __builtin_prefetch(m.point(u).data());
      }
    for (NodeId u : ring_.items()) __builtin_prefetch(m.cells_of(u).data());
    for (NodeId u : ring_.items())
      for (CellId d : m.cells_of(u)) __builtin_prefetch(m.corners(d).data());
  }

  CoarsenAttempt run(NodeId v) {
    CoarsenAttempt at;
    at.node = v;
    if (!v.is_valid() || v.idx() >= m.num_node_slots() || !m.is_alive(v)) {
      at.rule = "no such node";
      return at;
    }
    std::vector<CellId>& cells = cells_;
    cells.assign(m.cells_of(v).begin(), m.cells_of(v).end());
    prefetch_neighbourhood(cells);
    at.rule = edge_check(v);
    if (!at.rule.empty()) return at;
    auto& on_edge = on_edge_;  // a few dozen cells
    on_edge.clear();
    auto edge_elem = [&](CellId c) {
      for (const auto& [d, e] : on_edge)
        if (d == c) return e;
      const bool e = element_on_edge(c);
      on_edge.emplace_back(c, e);
      return e;
    };
    Stage furthest = kNone;
    auto note = [&](Stage s, CellId a, CellId b) {
      if (s >= furthest) {
        furthest = s;
        at.a = a;
        at.b = b;
      }
    };
    // Pairs of the node's elements that share a full face, in the thesis's
    // nested-loop order (i < j in the element list), found through the
    // adjacency rather than by testing every pair.
    auto& pairs = pairs_;
    pairs.clear();
    bool any_pair = false;
    for (std::size_t i = 0; i < cells.size(); ++i)
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId h = half_face(cells[i], lf);
        const HalfFaceId o = m.opposite(h);
        if (!o.is_valid() || m.is_master(o) || m.is_slave(h)) continue;
        const auto it = std::find(cells.begin(), cells.end(), cell_of(o));
        if (it == cells.end()) continue;
        const auto j = static_cast<std::size_t>(it - cells.begin());
        if (j > i) pairs.emplace_back(i, j);
      }
    std::sort(pairs.begin(), pairs.end());
    // candidates: plans_[0, n), reused from attempt to attempt
    std::size_t n = 0;
    for (const auto& [i, j] : pairs) {
      const CellId e1 = cells[i], e2 = cells[j];
      if (opt.pair_filter && !opt.pair_filter(e1, e2)) continue;
      any_pair = true;
      if (edge_elem(e1) || edge_elem(e2)) {
        note(kElementEdge, e1, e2);
        continue;
      }
      if (m.material(e1) != m.material(e2)) {
        note(kMaterial, e1, e2);
        continue;
      }
      const CellId a = std::min(e1, e2), b = std::max(e1, e2);
      int fa = -1;
      for (int lf = 0; lf < 6; ++lf) {
        const HalfFaceId o = m.opposite(half_face(a, lf));
        if (o.is_valid() && cell_of(o) == b) fa = lf;
      }
      if (n == plans_.size()) plans_.emplace_back();
      Plan& p = plans_[n];
      p.parent_sj = p.estimate = 0;
      Stage s = plan(a, fa, p);
      if (s == kNone) {
        HexPoints x;
        for (int k = 0; k < 8; ++k) x[k] = m.point(p.corners[k]);
        p.parent_sj = hex_scaled_jacobian(x);
        // the parent's own verification, before any edit (its corners do
        // not move)
        if (!(p.parent_sj > 0) && is_wedge(x))
          s = kWedge;
        else if (!(p.parent_sj > opt.min_scaled_jacobian) || p.parent_sj > 1.0)
          s = kDistorted;  // > 1 only for degenerate (Verdict's 1e30)
        else if (!(min_detj_centroid_gauss(x) > 0))
          s = kInverted;
      }
      if (s == kNone) s = dimple(p);
      if (s != kNone) {
        note(s, a, b);
        continue;
      }
      ++n;
    }
    if (!any_pair) note(kFaceMatch, CellId(), CellId());
    // The candidates ranked as the thesis's loop meets them or, for the
    // best pair, by the parent's own scaled Jacobian (stable: ties keep the
    // loop's order). The rank breaks every tie below.
    auto& order = order_;
    order.resize(n);
    for (std::size_t c = 0; c < n; ++c) order[c] = c;
    if (opt.best_pair)
      std::stable_sort(order.begin(), order.end(),
                       [this](std::size_t x, std::size_t y) {
                         return plans_[x].parent_sj > plans_[y].parent_sj;
                       });
    // A refusal names the furthest check any pair reached; among pairs that
    // reached it, the last in rank (the loop's own order of events).
    std::size_t furthest_rank = 0;
    bool ranked_note = false;
    auto note_ranked = [&](Stage s, const Plan& p) {
      if (s > furthest || (s == furthest && (!ranked_note ||
                                             p.rank >= furthest_rank))) {
        furthest = s;
        furthest_rank = p.rank;
        ranked_note = true;
        at.a = p.a;
        at.b = p.b;
      }
    };
    // Branch and bound over the candidates: the one with the highest upper
    // bound (the lowest rank among equals; in the thesis's order simply the
    // lowest rank) is preverified a batch further, or tried once preverified.
    // A trial that keeps its bound is the best pair: no one left can beat it.
    // Later ones are tried only while they could still beat the best found
    // (the highest worst quality; among equals, the lowest rank).
    for (std::size_t c = 0; c < n; ++c) {
      Plan& p = plans_[order[c]];
      p.rank = c;
      preverify_begin(p);
    }
    int best = -1;
    double best_q = -std::numeric_limits<double>::infinity();
    std::size_t best_rank = 0;
    // The best pair's edit stays open while no other needs the unchanged
    // mesh, when it left the boundary surface as it was: committing it then
    // is exactly rolling it back and applying it again.
    bool pending = false;
    for (;;) {
      Plan* next = nullptr;
      for (std::size_t c = 0; c < n; ++c) {
        Plan& q = plans_[order[c]];
        if (q.out) continue;
        if (!opt.best_pair) {
          next = &q;
          break;
        }
        if (!next || q.bound() > next->bound()) next = &q;
      }
      if (!next) break;
      Plan& p = *next;
      if (best >= 0 && (p.bound() < best_q ||
                        (p.bound() == best_q && p.rank > best_rank)))
        break;  // cannot beat it
      if (pending) {
        m.rollback_edit();
        pending = false;
      }
      if (!p.preverified()) {
        const Stage s = preverify_step(p);
        if (s != kNone) {
          p.out = true;
          note_ranked(s, p);
        }
        continue;
      }
      p.out = true;
      if (!moves_keep_hanging_nodes(p)) {  // apply() would refuse
        note_ranked(kGrading, p);
        continue;
      }
      ++at.pairs_tried;
      std::vector<CellId>& touched = touched_;
      double psj = 0, msj = 0;
      bool surf_changed = false;
      m.begin_edit();
      const Stage s = apply(p, touched, psj, msj, surf_changed);
      const bool better =
          s == kNone &&
          (best < 0 || msj > best_q || (msj == best_q && p.rank < best_rank));
      if (better && (!opt.best_pair || msj == p.bound())) {
        m.commit_edit();
        at.merged = true;
        at.rule.clear();
        at.a = p.a;
        at.b = p.b;
        at.parent_scaled_jacobian = psj;
        at.min_scaled_jacobian = msj;
        return at;
      }
      if (better) {
        best_q = msj;
        best = static_cast<int>(&p - plans_.data());
        best_rank = p.rank;
        at.parent_scaled_jacobian = psj;
        at.min_scaled_jacobian = msj;
        if (!surf_changed) {
          pending = true;
          continue;
        }
      }
      m.rollback_edit();
      bool changed = false;
      surf_update(touched, changed);
      if (s != kNone) note_ranked(s, p);
    }
    if (best >= 0) {
      const Plan& p = plans_[static_cast<std::size_t>(best)];
      if (pending) {
        m.commit_edit();
      } else {
        std::vector<CellId>& touched = touched_;
        double psj = 0, msj = 0;
        bool surf_changed = false;
        m.begin_edit();
        const Stage s = apply(p, touched, psj, msj, surf_changed);
        if (s != kNone) {  // cannot happen: the same plan passed before
          m.rollback_edit();
          bool changed = false;
          surf_update(touched, changed);
          at.rule = stage_name(s);
          return at;
        }
        m.commit_edit();
      }
      at.merged = true;
      at.rule.clear();
      at.a = p.a;
      at.b = p.b;
      return at;
    }
    at.rule = stage_name(furthest);
    return at;
  }
};

Coarsener::Coarsener(HexMesh& m, const CoarsenOptions& opt) : m_(m) {
  if (!m.has_adjacency()) m.build_adjacency();
  impl_ = std::make_unique<Impl>(m, opt);
}

Coarsener::~Coarsener() = default;

CoarsenAttempt Coarsener::coarsen_at(NodeId v) { return impl_->run(v); }

double Coarsener::boundary_area() const { return impl_->surf.area(m_); }

std::string to_json(const CoarsenAttempt& a) {
  auto id = [](auto x) {
    return x.is_valid() ? std::to_string(x.idx() + 1) : std::string("null");
  };
  char q[96];
  std::snprintf(q, sizeof q, "%.17g, \"min_scaled_jacobian\": %.17g",
                a.parent_scaled_jacobian, a.min_scaled_jacobian);
  std::string s = "{\"node\": " + id(a.node) + ", \"outcome\": \"" +
                  (a.merged ? "merged" : "refused") + "\"";
  if (!a.merged) s += ", \"rule\": \"" + a.rule + "\"";
  s += ", \"elements\": [" + id(a.a) + ", " + id(a.b) + "]";
  s += ", \"pairs_tried\": " + std::to_string(a.pairs_tried);
  if (a.merged) s += std::string(", \"parent_scaled_jacobian\": ") + q;
  return s + "}";
}

}  // namespace tthex
