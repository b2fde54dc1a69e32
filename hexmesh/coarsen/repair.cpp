// tthex -- repair smoothing after a merge (beyond the thesis, its future
// work): a near miss is merged with the floor lowered by the margin, the
// interior nodes around it are smoothed, and it is judged again by the
// floor, everything the smoothing changed included; else rolled back.
#include "hexmesh/coarsen/coarsen_detail.h"

#include <chrono>

namespace tthex {

const Plan* Coarsener::Impl::repair_near_misses(CoarsenAttempt& at) {
  const auto t0 = std::chrono::steady_clock::now();
  // the best bound first (a cascade's +inf, or a trial's failure beyond
  // the preverified cells, before the near misses' estimates); ties by rank
  std::stable_sort(near_.begin(), near_.end(),
                   [](const Plan* x, const Plan* y) {
                     return x->bound() > y->bound() ||
                            (x->bound() == y->bound() && x->rank < y->rank);
                   });
  const Plan* merged = nullptr;
  for (std::size_t i = 0; i < near_.size() && !merged; ++i) {
    if (static_cast<int>(i) >= opt.repair_candidates) break;
    const Plan& p = *near_[i];
    ++at.repairs_tried;
    double psj = 0, msj = 0;
    bool surf_changed = false;
    m.begin_edit();
    verify_floor_ = near_floor();
    Stage s = apply(p, touched_, psj, msj, surf_changed);
    verify_floor_ = opt.min_scaled_jacobian;
    at.repair_before = s == kNone ? msj : -2;
    at.repair_after = -2;
    if (s == kNone) s = repair(p, psj, msj, at.repair_after);
    if (s == kNone) {
      m.commit_edit();
      at.repaired = true;
      at.parent_scaled_jacobian = psj;
      at.min_scaled_jacobian = msj;
      merged = &p;
    } else {
      undo_trial();  // the smoothing's moves too: they are in the edit
    }
  }
  at.repair_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  return merged;
}

// The merge is made (inside the edit); check_ holds the parent and every
// cell it reshaped. The corners of those under the floor are smoothed (the
// interior ones move; on the smoothed hinge all the check_ cells' corners
// merged 260 near misses in 6.0 s, these 258 in 0.94 s), and the cells the
// smoothing may have changed join check_, all judged by the floor.
Stage Coarsener::Impl::repair(const Plan& p, double& psj, double& msj,
                              double& after) {
  repair_nodes_.clear();
  const std::vector<CellId>& cells = check_.items();
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (m.is_alive(cells[i]) && !(ck_sj_[i] > opt.min_scaled_jacobian))
      for (NodeId u : m.corners(cells[i])) repair_nodes_.insert(u);
  const LocalSmoother::Result r = smoother_->smooth(repair_nodes_.items());
  if (r.accepted == 0) return kDistorted;  // as it was: refused
  for (CellId d : r.cells)
    if (m.is_alive(d)) check_.insert(d);
  // the smoother re-placed the hanging nodes that follow a moved node;
  // every hanging node of those cells must be where its elements want it
  for (CellId d : r.cells) {
    if (!m.is_alive(d) || !m.is_transition(d)) continue;
    for (int s = 8; s < 26; ++s)
      if (const NodeId h = m.slot(d, s); h.is_valid() && !hanging_in_place(h))
        return kGrading;
  }
  // its worst quality, measured by the lowered floor; then, if it can
  // pass, judged by the floor (a wedge or inverted cell let through)
  verify_floor_ = near_floor();
  const Stage lenient = judge_checked(p, psj, msj);
  verify_floor_ = opt.min_scaled_jacobian;
  after = lenient == kNone ? msj : -2;
  if (!(after > opt.min_scaled_jacobian)) return kDistorted;
  return judge_checked(p, psj, msj);
}

}  // namespace tthex
