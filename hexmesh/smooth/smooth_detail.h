// tthex -- smoothing internals (private, not installed) shared by the
// smoother's files: smooth.cpp (the driver, the optimisers, the report),
// engine.cpp (node classes, the guarded move, the colouring), joint.cpp (the
// joint polish) and thesis.cpp (the thesis's smoothers).
#pragma once

#include "core/hex_mesh.h"
#include "core/parallel.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/smooth/smooth.h"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tthex::smooth_detail {

//! Corner nbr[a][k] is corner a with the sign of its k-th reference
//! coordinate flipped (its edge neighbour along axis k); opp[a] is the
//! opposite corner (all three flipped).
struct CornerTables {
  int nbr[8][3];
  int opp[8];
};
const CornerTables& corner_tables();

//! Edge matrix of corner a: column k = d x / d(k-th parameter) direction,
//! -s_k (x[nbr_k] - x[a]); det > 0 for a positive hex.
Mat3 corner_matrix(const HexPoints& x, int a);

//! Principal-axes matrix of a hex: column k = sum_b s_{b,k} x_b (the
//! centre term of Verdict's scaled Jacobian).
Mat3 centre_matrix(const HexPoints& x);

//! No edge at a moved node may end shorter than this times the node's
//! shortest edge before smoothing (the scaled Jacobian ignores lengths).
inline constexpr double kMinEdgeRatio = 0.3;

//! The shortest hex edge at node u.
double shortest_edge_at(const HexMesh& m, NodeId u);

//! Corner scaled Jacobian det(A) / (|a0| |a1| |a2|) (-1 for a zero column)
//! and, if g, its gradient w.r.t. the columns of A (smooth.cpp).
double sj_corner(const Mat3& A, Mat3* g);

//! surface / curve: on a curved boundary patch / along a curved crease,
//! sliding on the node's own initial boundary faces / crease edges
//! (SmoothOptions::curved_slide_angle).
enum class Kind : std::uint8_t {
  fixed,
  interior,
  plane,
  line,
  hanging,
  surface,
  curve
};

//! A sliding node's plane (p0, p1, p2) or line (p0, p1), copied from the
//! positions at classification (they never change: every move keeps nodes
//! exactly on them).
struct Constraint {
  Point p0, p1, p2;
  Point dir;  //!< unit normal (plane) or unit direction (line)
};

struct Counters {
  std::size_t tried = 0, accepted = 0, reverted = 0, boundary_rejected = 0;
  //! work units: hexes evaluated (a node visit counts its hexes; the joint
  //! polish each hex of a patch it evaluates)
  std::size_t work = 0;
  void add(const Counters& o) {
    work += o.work;
    tried += o.tried;
    accepted += o.accepted;
    reverted += o.reverted;
    boundary_rejected += o.boundary_rejected;
  }
};

//! Per-thread scratch.
struct Scratch {
  std::vector<NodeId> nodes;
  std::vector<Point> old;
  std::vector<CellId> cells;
  std::vector<std::uint8_t> ok;
};

//! Node classes, the dependencies of hanging nodes, per-cell validity, and
//! the guarded group move that every method uses.
class Engine {
 public:
  Engine(HexMesh& m, const SmoothOptions& opt);
  //! A local engine (LocalSmoother): every node fixed, nothing classified;
  //! localize() frees chosen nodes at the cost of their neighbourhood.
  struct Local {};
  Engine(HexMesh& m, const SmoothOptions& opt, Local);
  //! Local engine: makes the interior nodes among `nodes` movable (not on
  //! a boundary face, hanging in no cell) and finds the hanging nodes that
  //! follow them (through the transition elements they are corners of,
  //! and on); the cells of both are judged valid or not. The movable nodes
  //! go to `movable`, in the order given, the cells into `cells`. The
  //! previous localize()'s nodes are fixed again first.
  void localize(const std::vector<NodeId>& nodes, std::vector<NodeId>& movable,
                std::vector<CellId>& cells);

  HexMesh& mesh() { return m_; }
  [[nodiscard]] const HexMesh& mesh_view() const { return m_; }
  [[nodiscard]] Kind kind(NodeId v) const { return kind_[v.idx()]; }
  [[nodiscard]] bool movable(NodeId v) const {
    const Kind k = kind_[v.idx()];
    return k == Kind::interior || k == Kind::plane || k == Kind::line ||
           k == Kind::surface || k == Kind::curve;
  }
  //! True for a node that slides on a curved patch or crease.
  [[nodiscard]] bool curved(NodeId v) const {
    const Kind k = kind_[v.idx()];
    return k == Kind::surface || k == Kind::curve;
  }
  [[nodiscard]] const Constraint* constraint(NodeId v) const;
  //! True when no move of u changes the direction of edge (v, u) seen from
  //! the fixed node v: u is fixed, or slides on a line through v.
  [[nodiscard]] bool direction_fixed(NodeId v, NodeId u) const;
  //! True when hanging nodes follow v (it is a corner of a transition
  //! element whose midedge/midface nodes are placed from it).
  [[nodiscard]] bool has_dependents(NodeId v) const {
    return deps_.count(v.idx()) != 0;
  }
  [[nodiscard]] bool cell_ok(CellId c) const { return cell_ok_[c.idx()]; }
  //! The element check: the quality report's (det J > 0 at the centroid,
  //! the Gauss points and the corners of the corner hex, i.e. not inverted
  //! and DP > 0), and the centroid + Gauss points of the octants of a
  //! transition element.
  [[nodiscard]] bool cell_valid(CellId c) const;
  //! The keep-the-worst rule for the hexes that a move changes through the
  //! hanging nodes that follow it (the moved node's objective does not see
  //! that change): no corner scaled Jacobian of a hex with a moved hanging
  //! node as a corner may end below sj (-2: no such rule, the default).
  void set_dependent_floor(double sj) { dep_floor_ = sj; }

  //! opt's cache of exp(-beta sj) of every corner of every cell (the
  //! soft-min's weights; beta fixed for the run). A cell's entry is exact
  //! while its flag is set: a kept move clears the flags of the cells it
  //! touched, and the optimiser sets them again from what it evaluated. Off
  //! (nullptr) until enabled; 65 bytes per cell.
  void enable_corner_weights() {
    corner_w_.assign(m_.num_cell_slots(), {});
    corner_w_ok_.assign(m_.num_cell_slots(), 0);
  }
  [[nodiscard]] std::array<double, 8>* corner_weights(CellId c) {
    return corner_w_.empty() ? nullptr : &corner_w_[c.idx()];
  }
  [[nodiscard]] bool corner_weights_ok(CellId c) const {
    return !corner_w_ok_.empty() && corner_w_ok_[c.idx()];
  }
  void set_corner_weights_ok(CellId c) { corner_w_ok_[c.idx()] = 1; }

  //! Projects a direction onto the node's freedom (plane / line).
  [[nodiscard]] Point project_dir(NodeId v, const Point& d) const;
  //! Projects a position onto the node's plane / line (not exact), or onto
  //! the nearest point of its initial faces / crease edges (curved()).
  [[nodiscard]] Point project_point(NodeId v, const Point& q) const;

  //! Moves nodes[i] to targets[i] (non-movable nodes are skipped), snaps
  //! sliding nodes exactly onto their plane/line, re-places the hanging
  //! nodes that depend on them, and keeps the move only if no touched cell
  //! that was valid becomes invalid. Returns true when kept.
  bool try_move(const NodeId* nodes, const Point* targets, int n, Scratch& s,
                Counters& k);

  //! Greedy colouring of the movable nodes in id order: no two nodes of one
  //! colour touch a common cell.
  [[nodiscard]] std::vector<std::vector<NodeId>> colour() const;

  std::size_t count(Kind k) const;

 private:
  HexMesh& m_;
  const SmoothOptions& opt_;
  double diag_ = 1;
  std::vector<Kind> kind_;
  std::vector<std::uint32_t> cons_idx_;
  std::vector<Constraint> cons_;
  //! A curved() node's reference: ref_pts_[first] is its initial position,
  //! then (surface) `count` triples (a, c, b) of its initial boundary quads
  //! (v, a, c, b), or (curve) its two crease neighbours; dir is the unit
  //! mean normal (surface) or the crease's direction (curve), reach how
  //! far it may move.
  struct Curved {
    std::uint32_t first = 0, count = 0;
    Point dir;
    //! the farthest the node may end from its initial position
    //! (SmoothOptions::curved_slide_deviation)
    double reach = 0;
  };
  std::vector<Curved> curved_;
  std::vector<Point> ref_pts_;
  std::unordered_map<std::uint32_t, SlotParents> parents_;
  std::unordered_map<std::uint32_t, std::uint32_t> depth_;  // hanging nodes
  std::unordered_map<std::uint32_t, std::vector<NodeId>> deps_;
  std::vector<std::uint8_t> cell_ok_;
  std::vector<std::array<double, 8>> corner_w_;
  std::vector<std::uint8_t> corner_w_ok_;
  double dep_floor_ = -2;

  std::vector<NodeId> local_;  // localize()'s movable and hanging nodes

  void classify();
  void unlocalize();
  // localize()'s steps: the hanging nodes that follow the movable ones
  // (false when they do not resolve: a cycle), and their depth.
  bool local_dependents(const std::vector<NodeId>& movable);
  bool local_depths();
  void classify_boundary(NodeId v);
  // plane / line (true), else nothing set
  bool classify_exact(NodeId v,
                      const std::vector<std::array<NodeId, 4>>& faces);
  // surface / curve, else nothing set (curved.cpp)
  void classify_curved(NodeId v,
                       const std::vector<std::array<NodeId, 4>>& faces);
  [[nodiscard]] Point project_curved(NodeId v, const Point& q) const;
  [[nodiscard]] Point nearest_curved(const Curved& k, bool curve,
                                     const Point& q) const;
  bool snap(const Constraint& k, bool plane, Point& q) const;
  void collect_deps(NodeId v, std::vector<NodeId>& out) const;
  void roots(NodeId u, std::vector<NodeId>& out) const;
  bool dependents_above_floor(std::size_t first, const Scratch& s) const;
};

//! Runs f(node, scratch, counters) for every node, colour by colour; the
//! nodes of one colour are split into contiguous blocks over the threads.
//! Nodes of a colour are independent, so the result does not depend on the
//! thread count.
template <class F>
void for_colours(const std::vector<std::vector<NodeId>>& colours,
                 unsigned threads, std::vector<Scratch>& scratch,
                 std::vector<Counters>& counters, F&& f) {
  const unsigned t = static_cast<unsigned>(scratch.size());
  (void)threads;
  for (const auto& col : colours) {
    const std::size_t n = col.size();
    if (t <= 1 || n < 512) {
      for (NodeId v : col) f(v, scratch[0], counters[0]);
      continue;
    }
    parallel_blocks(n, t, 1,
                    [&](std::size_t b, std::size_t lo, std::size_t hi) {
                      for (std::size_t i = lo; i < hi; ++i)
                        f(col[i], scratch[b], counters[b]);
                    });
  }
}

//! The fixed boundary's cap on hex c's smallest corner scaled Jacobian (1:
//! no cap): at a fixed corner node v with two edges whose directions no move
//! can change (direction_fixed), the corner is at most |u1 x u2| (u the unit
//! edge directions) whatever the third edge does; with three, it is what it
//! is. The library's form of bench/surface_bound.py's bound (joint.cpp).
double corner_cap(const Engine& e, CellId c);

//! Joint polish (joint.cpp): for the hexes whose smallest corner
//! scaled Jacobian is under `target`, worst first, all movable corners of
//! the hex move together to raise the smallest corner scaled Jacobian that
//! depends on them (soft-min ascent, accepted only when the exact smallest
//! rises). Serial. Bounded: at most `max_patches` patches, at most
//! kPatchesPerBad patches per hex under the target at the start, and at
//! most `max_work` work units (Counters::work); a hex whose corner_cap() is
//! under the target and that is already within 1e-3 of it is skipped at
//! once.
struct JointStats {
  std::size_t patches = 0, improved = 0;
  std::size_t locked = 0;   //!< skipped: the worst corner's nodes are all fixed
  std::size_t capped = 0;   //!< skipped: at its corner_cap(), under the target
  std::size_t bad = 0;      //!< hexes under the target at the start
  std::size_t work = 0;     //!< work units spent
  bool budget_hit = false;  //!< stopped by a bound, not an empty heap
};
//! 64: the refined hinge (14 hexes under 0.25) needs 659 patches to reach
//! its surface cap; 4 per hex stopped it at 0.2343 instead of 0.2418.
inline constexpr std::size_t kPatchesPerBad = 64;
JointStats joint_polish(Engine& e, double target, std::size_t max_patches,
                        std::size_t max_work,
                        const std::vector<double>& ref_len, Scratch& s,
                        Counters& k);

//! Thesis routines (thesis.cpp); each counts the moves it tried, kept and
//! reverted in the Counters.
void iso_sweep(Engine& e, const std::vector<std::vector<NodeId>>& colours,
               double w, std::vector<Scratch>& s, std::vector<Counters>& k);
void skew_rotate_sweep(Engine& e, Scratch& s, Counters& k);
void ar_fix_sweep(Engine& e, Scratch& s, Counters& k);

}  // namespace tthex::smooth_detail
