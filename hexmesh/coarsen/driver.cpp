#include "hexmesh/coarsen/driver.h"

#include "core/error.h"
#include "core/hex_jacobian.h"
#include "core/progress.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <utility>

namespace tthex {

namespace {

// Scaled Jacobian of every cell slot (0 for dead ones).
std::vector<double> slot_scaled_jacobians(const HexMesh& m) {
  std::vector<double> sj(m.num_cell_slots(), 0);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)))
      sj[c] = hex_scaled_jacobian(m.cell_points(CellId(c)));
  return sj;
}

// The live cells of `cells` and their face neighbours, sorted, distinct.
std::vector<CellId> with_neighbours(const HexMesh& mesh,
                                    std::vector<CellId> cells) {
  std::vector<CellId> r;
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (CellId c : cells) {
    if (!mesh.is_alive(c)) continue;
    r.push_back(c);
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      if (mesh.opposite(h).is_valid()) r.push_back(cell_of(mesh.opposite(h)));
      if (const NcFace* nc = mesh.nc_face(h))
        for (int i = 0; i < nc->count; ++i) r.push_back(cell_of(nc->slaves[i]));
    }
  }
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end()), r.end());
  return r;
}

std::pair<double, double> min_mean(const std::vector<double>& v) {
  double mn = v.empty() ? 0 : 1e300, me = 0;
  for (double x : v) {
    mn = std::min(mn, x);
    me += x;
  }
  return {mn, v.empty() ? 0 : me / static_cast<double>(v.size())};
}

RegionQuality region_quality(const HexMesh& input,
                             const std::vector<double>& sj0,
                             const std::vector<CellId>& merged,
                             const HexMesh& m,
                             const std::vector<CellId>& parents) {
  std::vector<double> before, after;
  for (CellId c : with_neighbours(input, merged))
    before.push_back(sj0[c.idx()]);
  for (CellId c : with_neighbours(m, parents))
    after.push_back(hex_scaled_jacobian(m.cell_points(c)));
  RegionQuality q;
  q.hexes_before = before.size();
  q.hexes_after = after.size();
  std::tie(q.min_before, q.mean_before) = min_mean(before);
  std::tie(q.min_after, q.mean_after) = min_mean(after);
  return q;
}

}  // namespace

std::vector<NodeId> nodes_in(const HexMesh& m, const Region& r) {
  std::vector<NodeId> nodes;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.is_alive(NodeId(v)) && r.contains(m.point(NodeId(v))))
      nodes.emplace_back(v);
  return nodes;
}

namespace {

// Which cells count toward the goal (corner average inside a region; every
// cell when there is none), kept up to date merge by merge: the parent is
// tested again, the removed sibling leaves. (A neighbour reshaped by a
// shift keeps its membership.)
class GoalCount {
 public:
  GoalCount(const HexMesh& m, const std::vector<Region>& regions)
      : m_(m), regions_(regions), in_(m.num_cell_slots(), 0) {
    for (std::size_t c = 0; c < in_.size(); ++c)
      if (m.is_alive(CellId(c))) count_ += in_[c] = inside(CellId(c));
  }
  void merged(const CoarsenAttempt& at) {
    for (int i = 0; i < at.n_cells; ++i) {
      count_ -= in_[at.cells[i].idx()];
      in_[at.cells[i].idx()] = 0;
    }
    count_ += in_[at.a.idx()] = inside(at.a);
  }
  [[nodiscard]] std::size_t count() const { return count_; }

 private:
  bool inside(CellId c) const {
    if (regions_.empty()) return true;
    Point x = Point::Zero();
    for (NodeId v : m_.corners(c)) x += m_.point(v);
    x /= 8;
    for (const Region& r : regions_)
      if (r.contains(x)) return true;
    return false;
  }
  const HexMesh& m_;
  const std::vector<Region>& regions_;
  std::vector<char> in_;
  std::size_t count_ = 0;
};

bool in_any(const std::vector<Region>& rs, const Point& x) {
  for (const Region& r : rs)
    if (r.contains(x)) return true;
  return false;
}

// A cell with a corner in a kept region is not merged: opt's pair filter
// (and any it had) says so.
void keep_fine(const HexMesh& m, const std::vector<Region>& keep,
               CoarsenOptions& opt) {
  if (keep.empty()) return;
  auto fine = [&m, &keep](CellId c) {
    for (NodeId v : m.corners(c))
      if (in_any(keep, m.point(v))) return true;
    return false;
  };
  auto user = opt.pair_filter;
  opt.pair_filter = [fine, user](CellId a, CellId b) {
    return !fine(a) && !fine(b) && (!user || user(a, b));
  };
}

// The quality floor of the run: opt's, or the default resolved from the
// input's scaled Jacobians sj0.
double run_floor(const HexMesh& m, const std::vector<double>& sj0,
                 const CoarsenOptions& opt) {
  if (opt.min_scaled_jacobian >= 0) return opt.min_scaled_jacobian;
  double floor = CoarsenOptions::kDefaultFloor;
  for (std::size_t c = 0; c < sj0.size(); ++c)
    if (m.is_alive(CellId(c))) floor = std::min(floor, sj0[c]);
  return std::max(floor, 0.0);
}

}  // namespace

namespace {

// One run's state: the Coarsener, the goal's count, what the region's
// quality needs; sweep() is one sweep of the nodes with one block size.
struct RunState {
  HexMesh& m;
  const CoarsenRunOptions& opt;
  Coarsener& co;
  GoalCount& goal;
  CoarsenRun& run;
  std::size_t input_slots;
  std::vector<CellId> merged_cells, parents;
  std::size_t merged_this_pass = 0, floor_refusals = 0;

  [[nodiscard]] bool has_goal() const {
    return opt.target_ratio > 0 || opt.target_hexes > 0;
  }
  [[nodiscard]] bool reached() const {
    if (opt.target_hexes > 0 && m.num_cells() <= opt.target_hexes) return true;
    return opt.target_ratio > 0 &&
           static_cast<double>(goal.count()) <=
               opt.target_ratio * static_cast<double>(run.goal_hexes_before);
  }
  // A block sweep's refusal is no attempt of the node's yet (the pair
  // sweep tries it next): counted apart, not logged.
  void record(const CoarsenAttempt& at, bool last_size) {
    run.repairs_tried += static_cast<std::size_t>(at.repairs_tried);
    run.repaired += at.repaired ? 1 : 0;
    run.repair_seconds += at.repair_seconds;
    if (!at.merged && !last_size) {
      ++run.block_refused_by[at.rule];
      return;
    }
    if (at.merged) {
      ++run.merged;
      ++merged_this_pass;
      for (int i = 0; i < at.n_cells; ++i)
        if (at.cells[i].idx() < input_slots)
          merged_cells.push_back(at.cells[i]);
      parents.push_back(at.a);
      goal.merged(at);
    } else {
      ++run.refused;
      ++run.refused_by[at.rule];
      floor_refusals += at.rule == "verification: distorted";
    }
    if (opt.on_attempt) opt.on_attempt(at);
  }
  // Returns false when the goal was reached.
  bool sweep(const std::vector<NodeId>& tried, const std::string& stage,
             bool last_size) {
    Progress progress(stage, tried.size());
    std::size_t done = 0;
    for (NodeId v : tried) {
      progress.tick(done++);
      if (!m.is_alive(v)) continue;  // removed as redundant by a merge
      const CoarsenAttempt at = co.coarsen_at(v);
      record(at, last_size);
      if (at.merged && has_goal() && reached()) {
        progress.finish();
        return false;
      }
    }
    progress.finish();
    return true;
  }
};

}  // namespace

CoarsenRun coarsen_nodes(HexMesh& m, const std::vector<NodeId>& nodes,
                         const CoarsenRunOptions& opt) {
  const std::vector<double> sj0 = slot_scaled_jacobians(m);
  if (!m.has_adjacency()) m.build_adjacency();
  HexMesh input = m;  // for the region's neighbours before
  CoarsenOptions copt = opt.coarsen;
  copt.min_scaled_jacobian = run_floor(m, sj0, copt);
  keep_fine(m, opt.keep, copt);
  std::vector<NodeId> tried;
  for (NodeId v : nodes)
    if (!in_any(opt.keep, m.point(v))) tried.push_back(v);
  Coarsener co(m, copt);
  CoarsenRun run;
  run.quality_floor = co.min_scaled_jacobian();
  GoalCount goal(m, opt.regions);
  run.goal_hexes_before = goal.count();
  RunState st{m, opt, co, goal, run, input.num_cell_slots(), {}, {}};
  // Each pass sweeps the nodes once per block size, the largest first: a
  // 2x2x2 sweep before any 2x2 or pair takes cells a block would need (on a
  // structured box, node order would otherwise start with the boundary's
  // 2x2 blocks and misalign every block inside).
  std::vector<int> sizes;
  for (int size : {8, 4, 2})
    if (size <= opt.coarsen.max_cells && size >= opt.coarsen.min_cells)
      sizes.push_back(size);
  run.stopped = "passes";
  for (long pass = 0; pass < opt.passes && run.stopped == "passes"; ++pass) {
    if (st.has_goal() && st.reached()) {
      run.stopped = "goal";
      break;
    }
    ++run.passes;
    st.merged_this_pass = st.floor_refusals = 0;
    for (int size : sizes) {
      co.set_cell_range(size, size);
      std::string stage = "coarsening";
      if (opt.passes > 1) stage += ", pass " + std::to_string(pass + 1);
      if (sizes.size() > 1)
        stage += ", " + std::to_string(size) + "-cell merges";
      if (!st.sweep(tried, stage, size == sizes.back())) {
        run.stopped = "goal";
        break;
      }
    }
    if (run.stopped == "passes" && st.merged_this_pass == 0)
      run.stopped = st.floor_refusals > 0 ? "quality-floor" : "no-progress";
  }
  run.goal_hexes_after = goal.count();
  run.boundary_area = co.boundary_area();
  run.region = region_quality(input, sj0, st.merged_cells, m, st.parents);
  return run;
}

namespace {

std::string bounding_box(const HexMesh& m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Point lo = Point::Constant(kInf), hi = Point::Constant(-kInf);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.is_alive(NodeId(v))) {
      lo = lo.cwiseMin(m.point(NodeId(v)));
      hi = hi.cwiseMax(m.point(NodeId(v)));
    }
  char b[200];
  std::snprintf(b, sizeof b, "(%g, %g, %g) - (%g, %g, %g)", lo.x(), lo.y(),
                lo.z(), hi.x(), hi.y(), hi.z());
  return b;
}

}  // namespace

std::vector<NodeId> nodes_in_regions(const HexMesh& m,
                                     const std::vector<Region>& regions,
                                     const std::vector<std::string>& specs,
                                     const std::string& option,
                                     const std::string& name) {
  std::vector<NodeId> nodes;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const std::vector<NodeId> in = nodes_in(m, regions[i]);
    if (in.empty())
      throw InvalidInput(option + " " + (i < specs.size() ? specs[i] : "") +
                         ": no node of " + name +
                         " is inside (its nodes span " + bounding_box(m) + ")");
    nodes.insert(nodes.end(), in.begin(), in.end());
  }
  return nodes;
}

CoarsenRun coarsen_checked(HexMesh& m, const std::vector<NodeId>& nodes,
                           const CoarsenRunOptions& opt,
                           const std::string& name, TopologyReport* check) {
  if (!m.has_adjacency()) m.build_adjacency();
  if (const NonConformity nc = find_nonconforming_faces(m); nc.faces)
    throw TopologyError(name + ": non-conforming (" + std::to_string(nc.faces) +
                        " faces): " + nc.first +
                        "; coarsening needs a conforming mesh");
  CoarsenRun run = coarsen_nodes(m, nodes, opt);
  TopologyReport r = check_topology(m);
  if (!r.ok())
    throw TopologyError("coarsened mesh failed its check: " + r.problems[0]);
  if (check) *check = std::move(r);
  return run;
}

}  // namespace tthex
