// tthex -- smoothing of a hex mesh (SmoothMethod): the thesis's three
// smoothers (3.1.3: isoparametric smoothing of eq 3.1 `iso`, Skew Rotate
// `skew`, AR Fix `ar`, and the three in the thesis's order, `thesis`) and two
// optimisation-based smoothers/untanglers, each per node with an untangling
// phase: `opt` raises the corners' scaled Jacobians (the default, then a
// polish of the poor hexes and the joint polish), `cond` lowers the
// condition number (as Mesquite's and Cubit's condition-number smoothers).
//
// Invariants of every method (docs/smoothing.md):
//  - a node move is kept only if no touched element that was valid becomes
//    inverted (det J <= 0 at the centroid or a Gauss point; for 8-26-node
//    transition elements at the centroid or a Gauss point of any octant,
//    transition_min_detj()); otherwise it is reverted;
//  - interior nodes move freely; a boundary node slides only inside its
//    planar boundary patch (all boundary faces around it exactly coplanar,
//    exact orient3d) or along a straight feature edge (exactly collinear
//    crease neighbours), and its new position is snapped so that it is
//    EXACTLY on that plane/line (checked with the exact predicates; a move
//    that cannot be snapped exactly is rejected unless
//    SmoothOptions::boundary_tolerance > 0); all other boundary nodes are
//    fixed, so the boundary surface is unchanged, unless
//    SmoothOptions::curved_slide_angle lets the nodes of smooth curved
//    patches and creases slide on their initial faces / edges;
//  - hanging (midedge/midface) nodes of transition elements are never moved
//    on their own: they are re-placed at their edge midpoint / face centre
//    whenever a corner they depend on moves.
#pragma once

#include "core/hex_mesh.h"

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace tthex {

enum class SmoothMethod {
  iso,     //!< thesis eq 3.1, node by node
  skew,    //!< thesis Skew Rotate (KK skew angle outside the thesis's range)
  ar,      //!< thesis AR Fix (KK aspect ratio above the thesis's bound)
  thesis,  //!< skew, ar, iso in the thesis's order, per iteration
  opt,     //!< scaled-Jacobian optimiser with untangling (the best)
  cond,    //!< condition-number optimiser with untangling (Mesquite/Cubit)
};

//! "iso", "skew", "ar", "thesis", "opt", "cond".
std::string_view to_string(SmoothMethod m);
//! \throw InvalidInput for an unknown name
SmoothMethod parse_smooth_method(std::string_view name);

struct SmoothOptions {
  SmoothMethod method = SmoothMethod::opt;
  //! Sweeps over the nodes (thesis: rounds of the three routines). A sweep
  //! that accepts no move ends the smoothing early. 15: opt's mean still
  //! rises by about 0.002 per 5 sweeps after 10 (docs/smoothing.md).
  int iterations = 15;
  //! Weight w of eq 3.1 (0 = average of the opposite corners, 1 = average of
  //! the edge neighbours). 0.7 is the thesis's value; the weight study in
  //! bench/smooth_table.sh (docs/smoothing.md) kept it.
  double weight = 0.7;
  //! Let boundary nodes slide in exact planes / along exact straight edges.
  bool boundary_slide = true;
  //! 0: a sliding node must lie exactly on its plane/line (exact
  //! predicates). > 0: a snapped position within this fraction of the
  //! bounding-box diagonal of the plane/line is accepted too.
  double boundary_tolerance = 0;
  //! > 0 (degrees): a boundary node that is neither planar nor on a
  //! straight edge slides too when the boundary around it is curved but
  //! smooth (no two of its boundary faces turning by more than this), and
  //! along a crease (two of its edges where the faces turn by more) that
  //! bends by no more than this at the node; each stays on its own initial
  //! faces / crease edges (nearest point), so the boundary moves by a
  //! fraction of the local edge length times the turn (curved.cpp). 0: such
  //! nodes are fixed and the boundary is unchanged.
  double curved_slide_angle = 0;
  //! How far such a node may slide: no further from where it was than
  //! lets the faces it spans leave the boundary before by more than this
  //! fraction of the bounding-box diagonal (a node on faces whose normals
  //! differ by theta moves the faces it spans off them by at most its
  //! distance times sin theta; a boundary quad has up to 4 such corners).
  double curved_slide_deviation = 2.5e-4;
  //! Worker threads for the node sweeps (iso and opt); 0 = all hardware
  //! threads. Nodes are swept colour by colour (greedy colouring in node-id
  //! order, no two nodes of a colour share a touched element), so the
  //! result is bit-identical for every thread count.
  unsigned threads = 0;
  //! opt/cond: gradient steps per node and sweep (more sweeps pay more
  //! than more steps: docs/smoothing.md).
  int inner_steps = 1;
  //! opt: per node, maximise sum over its hexes of phi(S), S the soft-min
  //! (sharpness sj_sharpness) of the hex's 8 corner scaled Jacobians, phi(S)
  //! = S - exp(-sj_barrier (S - sj_floor)) / sj_barrier: the mean scaled
  //! Jacobian plus a barrier that lifts the hexes below about sj_floor
  //! (sj_barrier = 0: the mean alone). docs/smoothing.md has the study.
  double sj_sharpness = 60, sj_barrier = 30, sj_floor = 0.35;
  //! opt: a move is taken only if the smallest corner scaled Jacobian of
  //! the node's hexes stays >= the mesh's smallest at the start of the
  //! sweep: the worst corner of the mesh never gets worse.
  bool sj_keep_worst = true;
  //! opt/cond: after full_sweeps sweeps over every movable node, only the
  //! active set is swept: the nodes of the hexes under active_below and of
  //! the hexes around a node that moved by more than active_move times its
  //! shortest edge in the last sweep; the sweeps stop when the set's worst
  //! hex and its count under active_below stop improving. Off: every sweep
  //! visits every node (a mesh with hanging nodes always does).
  //! 7 / 0.4 / 0.2: on the joint, 0.65 of the node visits of 15 full
  //! sweeps for the same min and a mean 0.004 lower (docs/smoothing.md).
  bool active_set = true;
  int full_sweeps = 7;
  double active_below = 0.4;
  double active_move = 0.2;
  //! opt: after the sweeps, up to this many polish passes over the nodes of
  //! the hexes still under sj_floor (colour by colour, 4 steps per node);
  //! they stop when a pass stops gaining (docs/smoothing.md).
  int polish_sweeps = 20;
  //! opt: then the joint polish: hexes whose smallest corner scaled
  //! Jacobian is under joint_target, worst first, move all their movable
  //! corners together to raise the smallest corner that depends on them
  //! (at most joint_patches hexes, at most 64 per hex under the target, and
  //! no more work than the sweeps and polish passes; 0 = off).
  double joint_target = 0.25;
  std::size_t joint_patches = 20000;
};

//! Quality figures of one state of the mesh.
struct SmoothQuality {
  std::size_t elements = 0;
  double min_scaled_jacobian = 0, mean_scaled_jacobian = 0;
  std::size_t inverted = 0;        //!< det J <= 0 at centroid / Gauss point
  std::size_t dp_nonpositive = 0;  //!< thesis DP <= 0
  double dp_nonpositive_pct = 0;
  //! Outside the thesis's tolerances (outside_thesis_aspect(),
  //! outside_thesis_skew() of hexmesh/quality/report.h), or DP <= 0.
  std::size_t outside_tolerance = 0;
  double outside_tolerance_pct = 0;
  std::size_t scaled_jacobian_below_0_2 = 0;
  double volume = 0;  //!< sum of the trilinear volumes of the corners' hexes
};

struct SmoothReport {
  SmoothMethod method = SmoothMethod::opt;
  SmoothQuality before, after;
  int sweeps = 0;
  std::size_t sweep_visits = 0;  //!< node visits in the sweeps
  std::size_t moves_tried = 0;
  std::size_t accepted = 0;
  std::size_t reverted = 0;  //!< rejected: an element would become inverted
  std::size_t boundary_rejected = 0;  //!< could not be snapped exactly
  // node classes
  std::size_t interior_nodes = 0, plane_nodes = 0, line_nodes = 0,
              fixed_nodes = 0, hanging_nodes = 0;
  //! curved_slide_angle's nodes: on curved patches, along curved creases
  std::size_t surface_nodes = 0, curve_nodes = 0;
  std::size_t colours = 0;
  int polish_sweeps = 0;           //!< opt's polish passes run
  std::size_t polish_nodes = 0;    //!< node visits in them
  std::size_t joint_patches = 0;   //!< joint polish: hexes tried
  std::size_t joint_improved = 0;  //!< of which raised their worst corner
  //! joint polish: hexes skipped because their worst corner and its three
  //! edge neighbours are all fixed (nothing can lift them)
  std::size_t joint_locked = 0;
  //! joint polish: hexes skipped because the fixed boundary holds them at
  //! their cap (within 1e-3), under joint_target (surface_cap)
  std::size_t joint_capped = 0;
  std::size_t joint_bad = 0;  //!< hexes under joint_target at its start
  //! work units (hexes evaluated) of the sweeps and polish passes, and of
  //! the joint polish, which may not spend more than they did
  std::size_t sweep_work = 0, joint_work = 0;
  bool joint_budget_hit = false;  //!< the joint polish stopped on its budget
  //! the fixed boundary's cap on the smallest scaled Jacobian: at a fixed
  //! node with two edges that no move can turn, a corner is at most the
  //! sine of their angle (1: nothing capped; bench/surface_bound.py's bound
  //! on the hex mesh)
  double surface_cap = 1;
  double joint_seconds = 0;      //!< the joint polish's share of sweep_seconds
  double iterate_seconds = 0;    //!< the sweeps' share of sweep_seconds
  double polish_seconds = 0;     //!< the polish passes' share of sweep_seconds
  double volume_change = 0;      //!< after.volume - before.volume
  double volume_change_rel = 0;  //!< relative to before.volume
  double seconds = 0;            //!< smoothing alone (no quality figures)
  double classify_seconds = 0;   //!< node classes and colouring
  double sweep_seconds = 0;      //!< the sweeps (seconds - classify)
};

//! Quality figures of a mesh (threads as in SmoothOptions).
SmoothQuality smooth_quality(const HexMesh& m, unsigned threads = 0);

//! Smooths m in place. Node ids, cells and topology are unchanged. Builds
//! the adjacency when m has none.
//! \throw InvalidInput for a bad option (iterations < 0, weight outside
//! [0, 1], joint_target outside (-1, 1])
SmoothReport smooth(HexMesh& m, const SmoothOptions& opt = {});

//! Smooths chosen nodes of a mesh, call after call, at the cost of their
//! neighbourhood (after one allocation the size of the mesh, when built):
//! the coarsener's repair of the neighbourhood a merge reshaped. Only the
//! interior nodes among those given move (a node on a boundary face, or
//! hanging in a transition element, stays where it is), by SmoothMethod::
//! opt's node step: its objective (opt's sj_* parameters), its untangling
//! and its guarded move (no cell that was valid becomes invalid by the
//! quality report's own check, the hanging nodes that follow a moved node
//! are re-placed at their parents' midpoint or centre, no edge shorter
//! than kMinEdgeRatio of the shortest before), and no corner of the cells
//! around ends below the smallest they had (sj_keep_worst). At most
//! opt.iterations sweeps over the nodes in the order given, opt.inner_steps
//! steps per node, serial; a sweep that moves nothing ends it. The topology
//! is unchanged: an edit (HexMesh::begin_edit()) undoes every move.
class LocalSmoother {
 public:
  //! Builds the adjacency when m has none.
  explicit LocalSmoother(HexMesh& m, const SmoothOptions& opt = {});
  ~LocalSmoother();
  LocalSmoother(const LocalSmoother&) = delete;
  LocalSmoother& operator=(const LocalSmoother&) = delete;

  struct Result {
    std::size_t movable = 0;   //!< of the nodes given, those free to move
    std::size_t accepted = 0;  //!< moves kept
    int sweeps = 0;
    //! every cell a move could change: those of the movable nodes and of
    //! the hanging nodes that follow them (sorted)
    std::vector<CellId> cells;
  };
  Result smooth(const std::vector<NodeId>& nodes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! One-line-per-figure text of a report (the CLI prints it).
std::string format_smooth_report(const SmoothReport& r);

}  // namespace tthex
