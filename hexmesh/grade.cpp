// The coarse zone's coarsening: the goal is put as a whole-mesh hex count
// (the driver's goal regions are boxes and spheres, and a near: zone's
// outside is neither), the nodes tried are those clear of every zone.
#include "hexmesh/grade.h"

#include "core/error.h"

#include <cmath>

namespace tthex {

namespace {

Point centre(const HexMesh& m, CellId c) {
  Point s = Point::Zero();
  for (NodeId v : m.corners(c)) s += m.point(v);
  return s / 8.0;
}

bool in_any(const std::vector<SizeZone>& zones, const Point& p) {
  for (const SizeZone& z : zones)
    if (z.contains(p)) return true;
  return false;
}

}  // namespace

ZoneHexes count_zone_hexes(const HexMesh& m,
                           const std::vector<SizeZone>& zones) {
  ZoneHexes n;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)))
      ++(in_any(zones, centre(m, CellId(c))) ? n.fine : n.rest);
  return n;
}

GradeReport coarsen_coarse_zone(HexMesh& m, const GradeOptions& opt) {
  if (!(opt.coarsen_ratio > 0 && opt.coarsen_ratio < 1))
    throw InvalidInput("grade: the coarsening ratio must lie in (0, 1)");
  if (opt.sizing.zones.empty())
    throw InvalidInput("grade: no size zone (nothing says where to stay fine)");
  GradeReport rep;
  rep.before = count_zone_hexes(m, opt.sizing.zones);
  if (!m.has_adjacency()) m.build_adjacency();
  // a node is tried when every corner around it is outside the zones
  std::vector<char> inside(m.num_node_slots(), 0);
  for (std::size_t v = 0; v < m.num_node_slots(); ++v)
    if (m.is_alive(NodeId(v)))
      inside[v] = in_any(opt.sizing.zones, m.point(NodeId(v)));
  std::vector<NodeId> nodes;
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    if (!m.is_alive(NodeId(v))) continue;
    bool clear = true;
    for (CellId c : m.cells_of(NodeId(v)))
      for (NodeId w : m.corners(c)) clear &= !inside[w.idx()];
    if (clear) nodes.emplace_back(v);
  }
  rep.nodes_tried = nodes.size();
  CoarsenRunOptions ro;
  ro.coarsen.min_scaled_jacobian = opt.min_scaled_jacobian;
  // No repair smoothing here: it moves the interior corners around a merge,
  // and those may be corners of the fine zone's hexes, which --grade keeps
  // exactly as the ungraded mesh has them (tests/cli/grade.sh).
  ro.coarsen.repair_margin = 0;
  ro.passes = opt.passes;
  const double keep_rest =
      opt.coarsen_ratio * static_cast<double>(rep.before.rest);
  ro.target_hexes =
      rep.before.fine + static_cast<std::size_t>(std::ceil(keep_rest));
  for (const SizeZone& z : opt.sizing.zones)
    if (!z.patch) ro.keep.push_back(z.region);
  std::vector<std::pair<CellId, HexCorners>> fine;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)) && in_any(opt.sizing.zones, centre(m, CellId(c))))
      fine.emplace_back(CellId(c), m.corners(CellId(c)));
  rep.run = coarsen_nodes(m, nodes, ro);
  for (const auto& [c, corners] : fine)
    rep.fine_kept += m.is_alive(c) && m.corners(c) == corners;
  rep.after = count_zone_hexes(m, opt.sizing.zones);
  return rep;
}

}  // namespace tthex
