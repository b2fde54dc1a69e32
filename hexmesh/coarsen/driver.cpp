#include "hexmesh/coarsen/driver.h"

#include "core/hex_jacobian.h"
#include "core/progress.h"

#include <algorithm>
#include <utility>

namespace tthex {

namespace {

// Scaled Jacobian of every cell slot (0 for dead ones).
std::vector<double> slot_scaled_jacobians(const HexMesh& m) {
  std::vector<double> sj(m.num_cell_slots(), 0);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c))) sj[c] = hex_scaled_jacobian(m.cell_points(CellId(c)));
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
  for (CellId c : with_neighbours(input, merged)) before.push_back(sj0[c.idx()]);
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

CoarsenRun coarsen_nodes(HexMesh& m, const std::vector<NodeId>& nodes,
                         const CoarsenRunOptions& opt) {
  const std::vector<double> sj0 = slot_scaled_jacobians(m);
  if (!m.has_adjacency()) m.build_adjacency();
  HexMesh input = m;  // for the region's neighbours before
  std::vector<CellId> merged_cells, parents;
  CoarsenOptions copt = opt.coarsen;
  if (copt.min_scaled_jacobian < 0) {  // the default: keep what m had
    double floor = CoarsenOptions::kDefaultFloor;
    for (std::size_t c = 0; c < sj0.size(); ++c)
      if (m.is_alive(CellId(c))) floor = std::min(floor, sj0[c]);
    copt.min_scaled_jacobian = std::max(floor, 0.0);
  }
  Coarsener co(m, copt);
  CoarsenRun run;
  run.quality_floor = co.min_scaled_jacobian();
  Progress progress("coarsening",
                    nodes.size() * static_cast<std::size_t>(opt.passes));
  std::size_t done = 0;
  for (long pass = 0; pass < opt.passes; ++pass) {
    std::size_t merged_this_pass = 0;
    for (NodeId v : nodes) {
      progress.tick(done++);
      if (!m.is_alive(v)) continue;  // removed as redundant by a merge
      const CoarsenAttempt at = co.coarsen_at(v);
      if (at.merged) {
        ++run.merged;
        ++merged_this_pass;
        for (CellId c : {at.a, at.b})
          if (c.idx() < input.num_cell_slots()) merged_cells.push_back(c);
        parents.push_back(at.a);
      } else {
        ++run.refused;
        ++run.refused_by[at.rule];
      }
      if (opt.on_attempt) opt.on_attempt(at);
    }
    if (merged_this_pass == 0) break;
  }
  progress.finish();
  run.boundary_area = co.boundary_area();
  run.region = region_quality(input, sj0, merged_cells, m, parents);
  return run;
}

}  // namespace tthex
