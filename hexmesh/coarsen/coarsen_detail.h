// tthex -- the coarsener's internals, shared by its stages' files (private,
// not installed):
//   checks.cpp   the thesis's candidate checks (edge check, element edge,
//                dimple, boundary plane, wedge)
//   plan.cpp     the parent of a pair (plan), the midedge shift's
//                re-centring of hanging nodes
//   verify.cpp   preverification, the merge itself inside an edit
//                (apply), the boundary surface's update
//   coarsen.cpp  one attempt at a node: candidates, best-pair search,
//                commit or rollback
//   repair.cpp   repair smoothing of a near miss (LocalSmoother)
#pragma once

#include "hexmesh/coarsen/coarsen.h"

#include "core/error.h"
#include "core/hex_jacobian.h"
#include "core/predicates.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/smooth/smooth.h"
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

namespace coarsen_detail {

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

inline bool face_has(int f, int k) {
  for (int x : ref::kFace[f])
    if (x == k) return true;
  return false;
}

inline int local_index(const HexCorners& c, NodeId v) {
  for (int a = 0; a < 8; ++a)
    if (c[a] == v) return a;
  return -1;
}

// How far a pair got; the furthest refusal is reported.
enum Stage {
  kFiltered = -1,  // left out by CoarsenOptions::pair_filter: no refusal
  kNone = 0,
  kNoBlock,  // no 2x2x2 (or 2x2) block around the node at all
  kElementEdge,
  kMaterial,
  kGeneration,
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
inline const char* stage_name(Stage s) {
  switch (s) {
    case kNoBlock:
      return "no-block";
    case kElementEdge:
      return "element-edge";
    case kMaterial:
      return "material";
    case kGeneration:
      return "generation";
    case kFaceMatch:
      return "face-match";
    case kBinaryGrading:
      return "binary-grading";
    case kBoundaryMismatch:
      return "boundary-mismatch";
    case kDimple:
      return "dimple";
    case kBoundaryPlane:
      return "boundary-plane";
    case kGrading:
      return "grading";
    case kBoundarySurface:
      return "boundary-surface";
    case kDistorted:
      return "verification: distorted";
    case kInverted:
      return "verification: inverted";
    case kWedge:
      return "verification: wedge";
    default:
      return "no-pair";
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
  // the merged cells, a first (a and b for a pair; 4 or 8 for a block) and
  // for an 8-block its centre node (no slot of the parent: removed)
  std::array<CellId, 8> members{};
  int n_members = 2;
  NodeId centre;
  [[nodiscard]] bool member(CellId d) const {
    for (int i = 0; i < n_members; ++i)
      if (members[i] == d) return true;
    return false;
  }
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
  // a near miss (repair smoothing): the stage that would have refused it
  // (kNone: none); its cells are judged on to the margin below the floor
  Stage near = kNone;
  [[nodiscard]] bool preverified() const { return pv_next == pv_cells.size(); }
  // An upper bound of the worst quality the merge would leave: the estimate
  // so far, or +inf when a move can cascade (it reshapes cells beyond those
  // judged, either way)
  [[nodiscard]] double bound() const {
    return cascade ? std::numeric_limits<double>::infinity() : estimate;
  }
};

// The furthest check any pair reached, reported by a refusal. Among pairs
// that reached it in preverification or a trial: the last in rank (the
// thesis loop's own order of events).
struct Refusal {
  Stage stage = kNone;
  std::size_t rank = 0;
  bool ranked = false;
  CellId a, b;
  void note(Stage s, CellId x, CellId y) {
    if (s >= stage) {
      stage = s;
      a = x;
      b = y;
    }
  }
  void note_ranked(Stage s, const Plan& p) {
    if (s > stage || (s == stage && (!ranked || p.rank >= rank))) {
      stage = s;
      rank = p.rank;
      ranked = true;
      a = p.a;
      b = p.b;
    }
  }
};

}  // namespace coarsen_detail

using namespace coarsen_detail;

struct Coarsener::Impl {
  HexMesh& m;
  CoarsenOptions opt;
  BoundarySurface surf;
  double cos_edge, cos_wedge;
  // Scratch reused by every attempt (no per-attempt heap allocation once
  // warm); each is owned by one function below.
  std::vector<CellId> cells_;                               // run()
  std::vector<std::pair<CellId, bool>> on_edge_;            // run()
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;  // run()
  std::vector<Plan> plans_;                        // run(): first n_plans_
  std::vector<std::size_t> order_;                 // run(): candidates
  std::vector<CellId> touched_;                    // run() <-> apply()
  CellList seen_;                                  // preverify_begin()
  std::vector<HexPoints> ck_pts_;                  // apply(): check_'s
  std::vector<double> ck_sj_, ck_dj_;              // apply()
  std::vector<HexPoints> miss_pts_;                // apply()
  std::vector<std::size_t> miss_at_;               // apply()
  std::vector<double> miss_sj_;                    // apply()
  std::vector<HalfFaceId> partners_;               // apply()
  std::vector<std::pair<NodeId, CellId>> bcells_;  // merge_block()
  std::vector<int> edge_count_;                    // block_candidates()
  std::vector<NodeId> bnodes_, moved_;             // apply()
  std::vector<CellId> users_;                      // apply()
  CellList check_;                                 // apply()
  std::vector<CellId> rc_cells_;                   // recentre()
  std::vector<Point> star_pts_;                    // on_plane_of_star()
  IdList<NodeId> ring_;                            // prefetch_neighbourhood()
  // repair smoothing: its smoother (when opt.repair_margin > 0), the near
  // misses of an attempt, the floor verify_cells() judges by, the nodes
  std::unique_ptr<LocalSmoother> smoother_;
  std::vector<Plan*> near_;      // search()
  double verify_floor_ = 0;      // verify_cells(): the floor, or lowered
  IdList<NodeId> repair_nodes_;  // repair()
  // C1's siblings: per cell slot, how many times its volume doubled by
  // merges in this coarsener (0 for every input cell). Two cells merge only
  // when equal: a parent of 4 cells and one of 2 would put the shift's
  // midpoints in the middle of a 3-cell edge, off the neighbours' nodes.
  std::vector<std::uint8_t> gen_;
  [[nodiscard]] int generation(CellId c) const {
    return c.idx() < gen_.size() ? gen_[c.idx()] : 0;
  }
  void set_generation(CellId c, int g) {
    if (c.idx() >= gen_.size()) gen_.resize(m.num_cell_slots(), 0);
    gen_[c.idx()] = static_cast<std::uint8_t>(std::min(g, 255));
  }

  Impl(HexMesh& mesh, const CoarsenOptions& o)
      : m(mesh),
        opt(o),
        surf(mesh),
        cos_edge(std::cos(o.edge_angle_deg * kDeg)),
        cos_wedge(std::cos(o.wedge_angle_deg * kDeg)),
        verify_floor_(o.min_scaled_jacobian) {
    if (o.repair_margin > 0) {
      SmoothOptions so;
      so.iterations = o.repair_sweeps;
      smoother_ = std::make_unique<LocalSmoother>(mesh, so);
    }
  }

  // Repair smoothing: the lowest scaled Jacobian a near miss may reach
  // (the floor less its margin, a fraction of it: never 0 or below, where
  // a wedge's flat corner is held flat by a hanging node), and whether a
  // cell of scaled Jacobian sj that fails the floor is a near miss.
  [[nodiscard]] double near_floor() const {
    return opt.min_scaled_jacobian * (1 - opt.repair_margin);
  }
  [[nodiscard]] bool near_miss(double sj) const {
    return smoother_ && sj > near_floor() && sj > 0;
  }
  // Whether near miss p can be left unjudged: it cannot beat the near
  // misses that will be repaired (their bounds are final).
  [[nodiscard]] bool near_beaten(const Plan& p) const {
    if (near_.size() < static_cast<std::size_t>(opt.repair_candidates))
      return false;
    for (const Plan* q : near_)
      if (p.bound() > q->bound() ||
          (p.bound() == q->bound() && p.rank < q->rank))
        return false;
    return true;
  }
  // A cell of scaled Jacobian sj failing p by stage s: a near miss marks p
  // (with the first failure's stage) and is judged on (kNone); otherwise
  // the stage that refuses p: the first near miss's, if any, which is what
  // refused p before repairs existed.
  Stage fail(Plan& p, Stage s, double sj) const {
    // (a cascade's near miss is no candidate: on the smoothed hinge 20k of
    // them were repaired for 13 merges, the others refused by grading)
    if (!near_miss(sj) || p.cascade) return p.near != kNone ? p.near : s;
    if (p.near == kNone) p.near = s;
    return kNone;
  }

  [[nodiscard]] int free_face_count(CellId c) const;

  // 4.6: the node lies on a geometric edge (or has too few elements).
  std::string edge_check(NodeId v);

  // 4.7.1: the element is part of a boundary edge.
  bool element_on_edge(CellId c);

  // Builds the parent of a and b across a's face fa (conforming).
  Stage plan(CellId a, int fa, Plan& p);
  // plan()'s steps, in its order: the corners (jb: a's near corner k ->
  // b's local index of it); the staggered-edge refusal; the slots carried
  // over from a's far side and b's near side; the side faces; the midedge
  // shift's moves.
  Stage plan_corners(Plan& p, std::array<int, 8>& jb);
  Stage staggered_edges(const Plan& p);
  void plan_carried_slots(Plan& p, const std::array<int, 8>& jb);
  Stage plan_side_faces(Plan& p, const std::array<int, 8>& jb);
  void plan_moves(Plan& p);

  // 4.7.5 and the exact-boundary rule.
  Stage dimple(const Plan& p);

  // All boundary polygons around v exactly coplanar, and target on that
  // plane (to a few ulps: a midpoint is rounded). The plane's three points
  // are chosen from the points in lexicographic order, so that the answer
  // does not depend on the order the surface lists its faces in.
  bool on_plane_of_star(NodeId v, const Point& target);

  // Verification of the neighbours that the plan's moves reshape, without
  // editing the mesh: most refusals happen here, cheaply. The worst scaled
  // Jacobian among them (and the parent's) is an estimate of the final one;
  // apply() verifies again with the cascade and the octants. Lazily, a batch
  // at a time: preverify_begin() finds the cells, preverify_step() judges
  // the next batch and lowers the estimate; the estimate so far bounds the
  // final worst quality from above (p.bound()), unless a move can cascade.
  void preverify_begin(Plan& p);

  // Judges the next kBatch cells (their scaled Jacobians computed at once,
  // vectorized, then judged in order as one by one).
  Stage preverify_step(Plan& p);

  // Without a cascade, apply() refuses a plan whose move takes a node away
  // from its place as another element's hanging node (hanging_in_place()),
  // unless the node is removed (it is no other element's corner); found
  // here without the edit. With a cascade, apply() decides.
  bool moves_keep_hanging_nodes(const Plan& p);

  // Whether preverify_step(p) computed hex_scaled_jacobian(x) of cell c.
  static bool preverified(const Plan& p, CellId c, const HexPoints& x,
                          double& sj);

  // surf.update(m, cells), skipped when it has nothing to remove or add (it
  // would change nothing); `changed` is set when the surface was updated.
  bool surf_update(const std::vector<CellId>& cells, bool& changed);

  // Applies the plan inside an edit. Returns the failing stage or kNone and
  // the quality; the caller commits or rolls back. surf_changed: whether the
  // boundary surface was updated (else it is exactly as before).
  Stage apply(const Plan& p, std::vector<CellId>& touched, double& parent_sj,
              double& min_sj, bool& surf_changed);
  // apply()'s steps, in its order: the faces that must stay linked; the
  // merge and the moves; C6's removal of nodes that are no corner; the
  // grading checks after relinking (partners still linked, legal graded
  // patterns, conforming faces alike, midedge nodes on the parent's edges);
  // 4.7.7's verification of the changed cells.
  void collect_partners(const Plan& p);
  void merge_pair(const Plan& p);
  void merge_block(const Plan& p);
  void remove_orphan_nodes(const Plan& p, std::vector<CellId>& touched);
  bool grading_kept(const Plan& p, const std::vector<CellId>& touched);
  bool conforming_faces_match(const std::vector<CellId>& touched);
  bool parent_edges_carry_midedges(const Plan& p);
  Stage verify_cells(const Plan& p, const std::vector<CellId>& touched,
                     double& parent_sj, double& min_sj);
  // verify_cells()'s judgement of the cells in check_, by verify_floor_.
  Stage judge_checked(const Plan& p, double& parent_sj, double& min_sj);
  void check_scaled_jacobians(const Plan& p);

  // Re-centres the hanging nodes of transition elements having a moved node
  // as a corner; appends what moved. False when a boundary node would leave
  // its plane or the cascade does not settle.
  bool recentre(std::vector<NodeId>& moved);

  // Every element that has v as a hanging (optional) node still has it at
  // its edge's midpoint / face's centre.
  bool hanging_in_place(NodeId v);

  // The same with v at x, the plan's cells left out.
  bool hanging_in_place(NodeId v, const Point& x, const Plan& skip);

  // det J <= 0 at a corner whose two adjacent faces are nearly coplanar.
  bool is_wedge(const HexPoints& x);

  // An attempt reads the cells around the node, their nodes, and those
  // nodes' cells and points: on a big mesh each a cache miss, one after the
  // other. Requesting them level by level lets the misses overlap. (Hints
  // only: nothing here changes a result.)
  void prefetch_neighbourhood(const std::vector<CellId>& cells);

  // 4- and 8-element blocks (block.cpp): the block of n cells around v
  // (n = 8: all of v's cells; n = 4: those around v's edge to w) as a
  // parent plan, its checks; the candidates of one size into plans_[0, k).
  Stage plan_block(NodeId v, NodeId w, int n, Plan& p);
  Stage place_block(NodeId v, NodeId w, int n, Plan& p,
                    std::array<NodeId, 27>& lat, std::array<int, 3>& lo,
                    std::array<int, 3>& hi);
  Stage block_faces(const Plan& p, const std::array<NodeId, 27>& lat,
                    const std::array<int, 3>& lo, const std::array<int, 3>& hi);
  Stage block_staggered_edges(const Plan& p);
  Stage block_dimple(const Plan& p);
  std::size_t block_candidates(NodeId v, int n, Refusal& why);

  //! One attempt at node v (Coarsener::coarsen_at).
  CoarsenAttempt run(NodeId v);
  // run()'s steps: element_on_edge() cached per attempt; the parent's own
  // verification; the candidate pairs into plans_[0, n); their ranking and
  // preverification's start; the branch and bound; a trial merge inside an
  // edit and its rollback.
  bool edge_element(CellId c);
  Stage judge_parent(Plan& p);
  std::size_t candidates(Refusal& why);
  void rank_candidates(std::size_t n);
  Plan* next_candidate(std::size_t n);
  const Plan* search(std::size_t n, CoarsenAttempt& at, Refusal& why);
  const Plan* search_size(NodeId v, int size, CoarsenAttempt& at, Refusal& why);
  Stage trial(const Plan& p, double& psj, double& msj, bool& surf_changed);
  void undo_trial();
  // Repair smoothing (repair.cpp): the near misses of search(), the best
  // first, merged with the floor lowered by the margin, smoothed, judged
  // again by the floor; the one that passes (committed), or nullptr.
  const Plan* repair_near_misses(CoarsenAttempt& at);
  bool set_aside_near_miss(Plan& p, Refusal& why);
  Stage repair(const Plan& p, double& psj, double& msj, double& after);
};

}  // namespace tthex
