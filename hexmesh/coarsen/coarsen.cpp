// tthex -- one coarsening attempt at a node: the candidate pairs, the
// best-pair search (branch and bound), commit or rollback.
#include "hexmesh/coarsen/coarsen_detail.h"

namespace tthex {

// An attempt reads the cells around the node, their nodes, and those
// nodes' cells and points: on a big mesh each a cache miss, one after the
// other. Requesting them level by level lets the misses overlap. (Hints
// only: nothing here changes a result.)
void Coarsener::Impl::prefetch_neighbourhood(const std::vector<CellId>& cells) {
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

CoarsenAttempt Coarsener::Impl::run(NodeId v) {
  CoarsenAttempt at;
  at.node = v;
  if (!v.is_valid() || v.idx() >= m.num_node_slots() || !m.is_alive(v)) {
    at.rule = "no such node";
    return at;
  }
  cells_.assign(m.cells_of(v).begin(), m.cells_of(v).end());
  prefetch_neighbourhood(cells_);
  at.rule = edge_check(v);
  if (!at.rule.empty()) return at;
  Refusal why;
  on_edge_.clear();
  const Plan* p = nullptr;
  for (int size : {8, 4, 2}) {  // the largest block first
    if (size > opt.max_cells || size < opt.min_cells) continue;
    p = search_size(v, size, at, why);
    if (p || !at.rule.empty()) break;
  }
  if (p) {
    at.merged = true;
    at.rule.clear();
    at.a = p->a;
    at.b = p->b;
    at.n_cells = p->n_members;
    std::copy(p->members.begin(), p->members.begin() + p->n_members,
              at.cells.begin());
    // a pair doubles the volume once, a 2x2 block twice, a 2x2x2 one thrice
    const int doublings = p->n_members == 8 ? 3 : p->n_members == 4 ? 2 : 1;
    set_generation(p->a, generation(p->a) + doublings);
    return at;
  }
  if (at.rule.empty()) at.rule = stage_name(why.stage);
  at.a = why.a;
  at.b = why.b;
  return at;
}

bool Coarsener::Impl::edge_element(CellId c) {
  for (const auto& [d, e] : on_edge_)  // a few dozen cells
    if (d == c) return e;
  const bool e = element_on_edge(c);
  on_edge_.emplace_back(c, e);
  return e;
}

Stage Coarsener::Impl::judge_parent(Plan& p) {
  HexPoints x;
  for (int k = 0; k < 8; ++k) x[k] = m.point(p.corners[k]);
  p.parent_sj = hex_scaled_jacobian(x);
  p.near = kNone;
  p.cascade = false;  // known in preverify_begin()
  // the parent's own verification, before any edit (its corners do not
  // move but by a repair)
  const double sj = p.parent_sj;
  Stage s = kNone;
  if (sj > 1.0) return kDistorted;  // only for degenerate (Verdict's 1e30)
  if (!(sj > 0) && is_wedge(x)) s = fail(p, kWedge, sj);
  if (s == kNone && !(sj > opt.min_scaled_jacobian))
    s = fail(p, kDistorted, sj);
  if (s == kNone && !(min_detj_centroid_gauss(x) > 0))
    s = fail(p, kInverted, sj);
  return s;
}

// The candidates of one size (8, 4 or 2 cells), ranked and searched.
const Plan* Coarsener::Impl::search_size(NodeId v, int size, CoarsenAttempt& at,
                                         Refusal& why) {
  const std::size_t n =
      size == 2 ? candidates(why) : block_candidates(v, size, why);
  rank_candidates(n);
  return search(n, at, why);
}

std::size_t Coarsener::Impl::candidates(Refusal& why) {
  const std::vector<CellId>& cells = cells_;
  // Pairs of the node's elements that share a full face, in the thesis's
  // nested-loop order (i < j in the element list), found through the
  // adjacency rather than by testing every pair.
  pairs_.clear();
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(cells[i], lf);
      const HalfFaceId o = m.opposite(h);
      if (!o.is_valid() || m.is_master(o) || m.is_slave(h)) continue;
      const auto it = std::find(cells.begin(), cells.end(), cell_of(o));
      if (it == cells.end()) continue;
      const auto j = static_cast<std::size_t>(it - cells.begin());
      if (j > i) pairs_.emplace_back(i, j);
    }
  std::sort(pairs_.begin(), pairs_.end());
  // candidates: plans_[0, n), reused from attempt to attempt
  std::size_t n = 0;
  bool any_pair = false;
  for (const auto& [i, j] : pairs_) {
    const CellId e1 = cells[i], e2 = cells[j];
    if (opt.pair_filter && !opt.pair_filter(e1, e2)) continue;
    any_pair = true;
    if (edge_element(e1) || edge_element(e2)) {
      why.note(kElementEdge, e1, e2);
      continue;
    }
    if (m.material(e1) != m.material(e2)) {
      why.note(kMaterial, e1, e2);
      continue;
    }
    if (generation(e1) != generation(e2)) {
      why.note(kGeneration, e1, e2);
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
    if (s == kNone) s = judge_parent(p);
    if (s == kNone) s = dimple(p);
    if (s != kNone) {
      why.note(s, a, b);
      continue;
    }
    ++n;
  }
  if (!any_pair) why.note(kFaceMatch, CellId(), CellId());
  return n;
}

void Coarsener::Impl::rank_candidates(std::size_t n) {
  // The candidates ranked as the thesis's loop meets them or, for the best
  // pair, by the parent's own scaled Jacobian (stable: ties keep the loop's
  // order). The rank breaks every tie in search().
  order_.resize(n);
  for (std::size_t c = 0; c < n; ++c) order_[c] = c;
  if (opt.best_pair)
    std::stable_sort(order_.begin(), order_.end(),
                     [this](std::size_t x, std::size_t y) {
                       return plans_[x].parent_sj > plans_[y].parent_sj;
                     });
  for (std::size_t c = 0; c < n; ++c) {
    Plan& p = plans_[order_[c]];
    p.rank = c;
    preverify_begin(p);
  }
}

Plan* Coarsener::Impl::next_candidate(std::size_t n) {
  Plan* next = nullptr;
  for (std::size_t c = 0; c < n; ++c) {
    Plan& q = plans_[order_[c]];
    if (q.out) continue;
    if (!opt.best_pair) return &q;
    if (!next || q.bound() > next->bound()) next = &q;
  }
  return next;
}

Stage Coarsener::Impl::trial(const Plan& p, double& psj, double& msj,
                             bool& surf_changed) {
  m.begin_edit();
  return apply(p, touched_, psj, msj, surf_changed);
}

void Coarsener::Impl::undo_trial() {
  m.rollback_edit();
  bool changed = false;
  surf_update(touched_, changed);
}

// A near miss is not tried in the search: it is refused unless repaired
// after it (repair_near_misses()), and one that cannot beat the near
// misses kept is judged no further. Whether p was set aside so.
bool Coarsener::Impl::set_aside_near_miss(Plan& p, Refusal& why) {
  if (p.near == kNone || (!p.preverified() && !near_beaten(p))) return false;
  p.out = true;
  why.note_ranked(p.near, p);
  if (p.preverified() && !p.cascade && moves_keep_hanging_nodes(p))
    near_.push_back(&p);
  return true;
}

// Branch and bound over the candidates: the one with the highest upper bound
// (the lowest rank among equals; in the thesis's order simply the lowest
// rank) is preverified a batch further, or tried once preverified. A trial
// that keeps its bound is the best pair: no one left can beat it. Later ones
// are tried only while they could still beat the best found (the highest
// worst quality; among equals, the lowest rank). Returns the merged plan
// (committed), or nullptr with `why` (or at.rule) saying what refused.
const Plan* Coarsener::Impl::search(std::size_t n, CoarsenAttempt& at,
                                    Refusal& why) {
  const Plan* best = nullptr;
  double best_q = -std::numeric_limits<double>::infinity();
  // The best pair's edit stays open while no other needs the unchanged
  // mesh, when it left the boundary surface as it was: committing it then
  // is exactly rolling it back and applying it again.
  bool pending = false;
  near_.clear();
  while (Plan* next = next_candidate(n)) {
    Plan& p = *next;
    if (best &&
        (p.bound() < best_q || (p.bound() == best_q && p.rank > best->rank)))
      break;  // cannot beat it
    if (pending) {
      m.rollback_edit();
      pending = false;
    }
    if (set_aside_near_miss(p, why)) continue;
    if (!p.preverified()) {
      const Stage s = preverify_step(p);
      if (s != kNone) {
        p.out = true;
        why.note_ranked(s, p);
      }
      continue;
    }
    p.out = true;
    if (!moves_keep_hanging_nodes(p)) {  // apply() would refuse
      why.note_ranked(kGrading, p);
      continue;
    }
    ++at.pairs_tried;
    double psj = 0, msj = 0;
    bool surf_changed = false;
    const Stage s = trial(p, psj, msj, surf_changed);
    const bool better = s == kNone && (!best || msj > best_q ||
                                       (msj == best_q && p.rank < best->rank));
    if (better && (!opt.best_pair || msj == p.bound())) {
      m.commit_edit();
      at.parent_scaled_jacobian = psj;
      at.min_scaled_jacobian = msj;
      return &p;
    }
    if (better) {
      best_q = msj;
      best = &p;
      at.parent_scaled_jacobian = psj;
      at.min_scaled_jacobian = msj;
      if (!surf_changed) {
        pending = true;
        continue;
      }
    }
    undo_trial();
    if (s != kNone) why.note_ranked(s, p);
  }
  if (!best) return near_.empty() ? nullptr : repair_near_misses(at);
  if (pending) {
    m.commit_edit();
    return best;
  }
  double psj = 0, msj = 0;
  bool surf_changed = false;
  const Stage s = trial(*best, psj, msj, surf_changed);
  if (s != kNone) {  // cannot happen: the same plan passed before
    undo_trial();
    at.rule = stage_name(s);
    return nullptr;
  }
  m.commit_edit();
  return best;
}

Coarsener::Coarsener(HexMesh& m, const CoarsenOptions& opt) : m_(m) {
  if (!m.has_adjacency()) m.build_adjacency();
  CoarsenOptions o = opt;
  if (o.min_scaled_jacobian < 0)
    o.min_scaled_jacobian = default_quality_floor(m);
  impl_ = std::make_unique<Impl>(m, o);
}

double Coarsener::min_scaled_jacobian() const {
  return impl_->opt.min_scaled_jacobian;
}

double default_quality_floor(const HexMesh& m) {
  double floor = CoarsenOptions::kDefaultFloor;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)))
      floor = std::min(floor, hex_scaled_jacobian(m.cell_points(CellId(c))));
  return std::max(floor, 0.0);
}

Coarsener::~Coarsener() = default;

CoarsenAttempt Coarsener::coarsen_at(NodeId v) { return impl_->run(v); }

void Coarsener::set_cell_range(int min_cells, int max_cells) {
  impl_->opt.min_cells = min_cells;
  impl_->opt.max_cells = max_cells;
}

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
  // the pair tried; absent when the node had none (refused before pairing)
  if (a.merged && a.n_cells > 0) {
    s += ", \"elements\": [";
    for (int i = 0; i < a.n_cells; ++i) s += (i ? ", " : "") + id(a.cells[i]);
    s += "]";
  } else if (a.a.is_valid() && a.b.is_valid()) {
    s += ", \"elements\": [" + id(a.a) + ", " + id(a.b) + "]";
  }
  s += ", \"pairs_tried\": " + std::to_string(a.pairs_tried);
  if (a.repairs_tried > 0) {
    char r[96];
    std::snprintf(r, sizeof r,
                  ", \"repair_before\": %.6g, \"repair_after\": %.6g",
                  a.repair_before, a.repair_after);
    s += ", \"repairs_tried\": " + std::to_string(a.repairs_tried) + r;
  }
  if (a.repaired) s += ", \"repaired\": true";
  if (a.merged) s += std::string(", \"parent_scaled_jacobian\": ") + q;
  return s + "}";
}

}  // namespace tthex
