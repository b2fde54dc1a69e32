// tthex -- the solver-mesh model shared by the .inp/.k/.exo/.mesh writers:
// checks, boundary nodes, hanging-node equations, exact lattice export.
#include "core/error.h"
#include "core/file_io.h"
#include "core/reference_hex.h"
#include "hexmesh/shape.h"
#include "hexmesh/solver_io.h"
#include "hexmesh/transition.h"

#include <algorithm>
#include <set>
#include <unordered_map>

namespace tthex {

namespace {

std::string hex_name(CellId c) { return "hex " + std::to_string(c.idx() + 1); }
std::string node_name(NodeId v) {
  return v.is_valid() ? "node " + std::to_string(v.idx() + 1) : "no node";
}

std::uint64_t edge_key(NodeId a, NodeId b) {
  if (b < a) std::swap(a, b);
  return (std::uint64_t(a.idx()) << 32) | b.idx();
}

std::array<std::uint32_t, 4> face_key(std::array<NodeId, 4> q) {
  std::array<std::uint32_t, 4> k;
  for (int i = 0; i < 4; ++i) k[i] = q[i].idx();
  std::sort(k.begin(), k.end());
  return k;
}

void note(SolverMeshCheck& r, std::size_t& counter, std::string msg) {
  ++counter;
  if (r.problems.size() < 50) r.problems.push_back(std::move(msg));
}

// Reference coordinates of node v in cell c (a corner or slot), or false.
bool node_rst(const HexMesh& m, CellId c, NodeId v, std::array<double, 3>& out) {
  for (int s = 0; s < 26; ++s)
    if (m.slot(c, s) == v) {
      const auto r = ref::slot_rst(s);
      out = {double(r[0]), double(r[1]), double(r[2])};
      return true;
    }
  return false;
}

// The coarse element's trace on a graded face must equal each finer face's
// trace: same nodal weights at sample points of every finer face (a face
// with a midedge node parallel to a 2:1 split, say, kinks on the coarse side
// only).
void check_traces(const HexMesh& m, HalfFaceId master, const NcFace& nc, SolverMeshCheck& r) {
  const CellId c = cell_of(master);
  const SlotMask mc = slot_mask(m, c);
  ShapeValues a, b;
  for (int i = 0; i < nc.count; ++i) {
    const CellId sc = cell_of(nc.slaves[i]);
    const int sf = local_face(nc.slaves[i]);
    const SlotMask ms = slot_mask(m, sc);
    std::array<std::array<double, 3>, 4> pc, ps;
    const auto q = m.face_corners(sc, sf);
    bool ok = true;
    for (int k = 0; k < 4; ++k) {
      ok &= node_rst(m, c, q[k], pc[k]);
      ok &= node_rst(m, sc, q[k], ps[k]);
    }
    if (!ok) continue;
    double worst = 0;
    for (double al : {0.25, 0.5, 0.75})
      for (double be : {0.25, 0.5, 0.75}) {
        const double w[4] = {(1 - al) * (1 - be), al * (1 - be), al * be, (1 - al) * be};
        std::array<double, 3> xc{}, xs{};
        for (int k = 0; k < 4; ++k)
          for (int d = 0; d < 3; ++d) {
            xc[d] += w[k] * pc[k][d];
            xs[d] += w[k] * ps[k][d];
          }
        transition_shape(mc, xc[0], xc[1], xc[2], a);
        transition_shape(ms, xs[0], xs[1], xs[2], b);
        std::map<std::uint32_t, double> diff;
        for (int s = 0; s < 26; ++s) {
          if (mc & (1u << s)) diff[m.slot(c, s).idx()] += a.n[s];
          if (ms & (1u << s)) diff[m.slot(sc, s).idx()] -= b.n[s];
        }
        for (const auto& [v, d] : diff) worst = std::max(worst, std::abs(d));
      }
    if (worst > 1e-9)
      note(r, r.broken_grading,
           hex_name(c) + " and the finer " + hex_name(sc) + " do not conform on face " +
               std::to_string(local_face(master)) + " of " + hex_name(c) +
               " (the coarse face's midedge/midface nodes do not match the finer faces; "
               "interpolation weights differ by " + std::to_string(worst) + ")");
  }
}

}  // namespace

SolverMeshCheck check_solver_mesh(const HexMesh& m, bool element_traces) {
  SolverMeshCheck r;
  std::unordered_map<std::uint64_t, std::pair<NodeId, CellId>> edges;
  std::map<std::array<std::uint32_t, 4>, std::pair<NodeId, CellId>> faces;
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    const double dj = transition_min_detj(m, c);
    if (!(dj > 0))
      note(r, r.inverted, hex_name(c) + ": inverted (min det J " + std::to_string(dj) + ")");
    const SlotMask mask = slot_mask(m, c);
    if (!is_legal_slot_mask(mask))
      note(r, r.illegal_slots,
           hex_name(c) + ": a midface node without the 4 midedge nodes of its face");
    const auto& cc = m.corners(c);
    for (int e = 0; e < 12; ++e) {
      const NodeId mid = m.slot(c, 8 + e);
      const auto key = edge_key(cc[ref::kEdge[e][0]], cc[ref::kEdge[e][1]]);
      auto [it, fresh] = edges.try_emplace(key, mid, c);
      if (!fresh && it->second.first != mid)
        note(r, r.broken_grading,
             hex_name(it->second.second) + " and " + hex_name(c) + " share the edge " +
                 node_name(cc[ref::kEdge[e][0]]) + "-" + node_name(cc[ref::kEdge[e][1]]) +
                 " but not its midedge node (" + node_name(it->second.first) + " vs " +
                 node_name(mid) + ")");
    }
    for (int f = 0; f < 6; ++f) {
      const NodeId mid = m.slot(c, 20 + f);
      auto [it, fresh] = faces.try_emplace(face_key(m.face_corners(c, f)), mid, c);
      if (!fresh && it->second.first != mid)
        note(r, r.broken_grading,
             hex_name(it->second.second) + " and " + hex_name(c) +
                 " share a face but not its midface node");
    }
  }
  // graded faces: 2 or 4 finer faces made of the coarse face's nodes
  for (const auto& [hidx, nc] : m.nc_faces()) {
    const HalfFaceId h(hidx);
    const CellId c = cell_of(h);
    if (!m.is_alive(c)) continue;
    const int lf = local_face(h);
    std::set<std::uint32_t> allowed;
    for (NodeId v : m.face_corners(c, lf)) allowed.insert(v.idx());
    int mids = 0;
    for (int e : ref::kFaceEdge[lf])
      if (NodeId v = m.slot(c, 8 + e); v.is_valid()) {
        allowed.insert(v.idx());
        ++mids;
      }
    const NodeId fm = m.slot(c, 20 + lf);
    if (fm.is_valid()) allowed.insert(fm.idx());
    const bool shape_ok = (nc.count == 4 && fm.is_valid()) || (nc.count == 2 && mids >= 2);
    if (!shape_ok)
      note(r, r.broken_grading,
           hex_name(c) + ": face " + std::to_string(lf) + " meets " + std::to_string(nc.count) +
               " finer faces but has " + std::to_string(mids) + " midedge and " +
               (fm.is_valid() ? "a" : "no") + " midface node");
    bool nodes_ok = true;
    for (int i = 0; i < nc.count; ++i)
      for (NodeId v : m.face_corners(nc.slaves[i]))
        if (!allowed.count(v.idx())) {
          nodes_ok = false;
          note(r, r.broken_grading,
               hex_name(cell_of(nc.slaves[i])) + ": " + node_name(v) + " hangs on face " +
                   std::to_string(lf) + " of " + hex_name(c) + " but is not one of its slot nodes");
        }
    if (nodes_ok && element_traces) check_traces(m, h, nc, r);
  }
  // faces matched on one side only: the finer side's nodes hang free
  const NonConformity nonconf = find_nonconforming_faces(m);
  if (nonconf.coarse_faces) {
    note(r, r.broken_grading,
         "non-conforming (" + std::to_string(nonconf.faces) + " faces): " + nonconf.first);
    r.broken_grading += nonconf.coarse_faces - 1;
  }
  return r;
}

void require_solver_mesh(const HexMesh& m, const std::string& what, bool element_traces) {
  const SolverMeshCheck r = check_solver_mesh(m, element_traces);
  if (r.ok()) return;
  std::string msg = what + ": the mesh is not fit for a solver (" + std::to_string(r.inverted) +
                    " inverted, " + std::to_string(r.illegal_slots) + " illegal slot sets, " +
                    std::to_string(r.broken_grading) + " broken 2:1 grading)";
  for (std::size_t i = 0; i < r.problems.size() && i < 10; ++i) msg += "; " + r.problems[i];
  throw TopologyError(msg);
}

std::vector<NodeId> boundary_nodes(const HexMesh& m) {
  TTHEX_CHECK(m.has_adjacency(), "boundary_nodes: the mesh has no adjacency");
  std::vector<std::uint8_t> on(m.num_node_slots(), 0);
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    for (int f = 0; f < 6; ++f) {
      if (!m.is_boundary(half_face(c, f))) continue;
      for (NodeId v : m.face_corners(c, f)) on[v.idx()] = 1;
      for (int e : ref::kFaceEdge[f])
        if (NodeId v = m.slot(c, 8 + e); v.is_valid()) on[v.idx()] = 1;
      if (NodeId v = m.slot(c, 20 + f); v.is_valid()) on[v.idx()] = 1;
    }
  }
  std::vector<NodeId> out;
  for (std::size_t v = 0; v < on.size(); ++v)
    if (on[v]) out.emplace_back(v);
  return out;
}

namespace {

using Terms = std::map<std::uint32_t, double>;  // mesh node idx -> weight

// Hanging-node equations for the constraints export, chains resolved. A
// node in the slots of several cells has a parent set per cell (its edge's
// ends or its face's corners); a parent set that leads back to the node
// (anisotropic 2:1 neighbours) is skipped for another one.
class Hanging {
 public:
  explicit Hanging(const HexMesh& m) {
    for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
      const CellId c(ci);
      if (!m.is_alive(c) || !m.is_transition(c)) continue;
      const auto& cc = m.corners(c);
      for (int s = 8; s < 26; ++s) {
        const NodeId v = m.slot(c, s);
        if (!v.is_valid()) continue;
        Terms t;
        if (s < 20) {
          for (int k : ref::kEdge[s - 8]) t[cc[k].idx()] += 0.5;
        } else {
          for (int k : ref::kFace[s - 20]) t[cc[k].idx()] += 0.25;
        }
        auto& cand = parents_[v.idx()];
        if (std::find(cand.begin(), cand.end(), t) == cand.end()) cand.push_back(std::move(t));
      }
    }
  }
  [[nodiscard]] bool hangs(std::uint32_t v) const { return parents_.count(v) != 0; }
  //! v in terms of free nodes only.
  const Terms& resolved(std::uint32_t v) {
    const Terms* r = try_resolve(v);
    if (!r)
      throw TopologyError("hanging node " + std::to_string(v + 1) +
                          " depends on itself through every choice of parents (staggered edges: "
                          "broken 2:1 grading)");
    return *r;
  }

 private:
  const Terms* try_resolve(std::uint32_t v) {
    if (auto it = done_.find(v); it != done_.end()) return &it->second;
    if (active_.count(v)) return nullptr;
    active_.insert(v);
    for (const Terms& cand : parents_.at(v)) {
      Terms out;
      bool ok = true;
      for (const auto& [p, w] : cand) {
        if (!hangs(p)) {
          out[p] += w;
          continue;
        }
        const Terms* sub = try_resolve(p);
        if (!sub) {
          ok = false;
          break;
        }
        for (const auto& [q, w2] : *sub) out[q] += w * w2;
      }
      if (ok) {
        active_.erase(v);
        return &done_.emplace(v, std::move(out)).first->second;
      }
    }
    active_.erase(v);
    return nullptr;
  }
  std::unordered_map<std::uint32_t, std::vector<Terms>> parents_;
  std::unordered_map<std::uint32_t, Terms> done_;
  std::set<std::uint32_t> active_;
};

}  // namespace

SolverMesh make_solver_mesh(const HexMesh& m, TransitionExport mode) {
  TTHEX_CHECK(m.has_adjacency(), "make_solver_mesh: the mesh has no adjacency");
  require_solver_mesh(m, std::string("solver export (") +
                           (mode == TransitionExport::Exact ? "exact" : "constraints") + ")",
                      mode == TransitionExport::Exact);
  SolverMesh s;
  s.material_names = m.material_names();
  const bool exact = mode == TransitionExport::Exact;
  // nodes that elements of the export use
  std::vector<std::uint8_t> used(m.num_node_slots(), 0);
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    for (NodeId v : m.corners(c)) used[v.idx()] = 1;
    if (m.is_transition(c)) {
      ++s.transition_cells;
      if (exact)
        for (int k = 8; k < 26; ++k)
          if (NodeId v = m.slot(c, k); v.is_valid()) used[v.idx()] = 1;
    }
  }
  std::vector<std::uint32_t> index(m.num_node_slots(), 0xffffffffu);
  std::int64_t next_label = 1;
  for (std::size_t v = 0; v < used.size(); ++v) {
    next_label = std::max<std::int64_t>(next_label, static_cast<std::int64_t>(v) + 2);
    if (!used[v]) continue;
    index[v] = static_cast<std::uint32_t>(s.points.size());
    s.points.push_back(m.point(NodeId(v)));
    s.labels.push_back(static_cast<std::int64_t>(v) + 1);
  }
  std::vector<std::uint8_t> dependent(s.points.size(), 0);
  auto add_point = [&](const Point& p) {
    s.points.push_back(p);
    s.labels.push_back(next_label++);
    dependent.push_back(1);
    return static_cast<std::uint32_t>(s.points.size() - 1);
  };
  std::unordered_map<std::uint64_t, std::uint32_t> new_edge;
  std::map<std::array<std::uint32_t, 4>, std::uint32_t> new_face;
  ShapeValues sv;
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    const auto& cc = m.corners(c);
    if (!exact || !m.is_transition(c)) {
      std::array<std::uint32_t, 8> h;
      for (int k = 0; k < 8; ++k) h[k] = index[cc[k].idx()];
      s.hexes.push_back(h);
      s.materials.push_back(m.material(c));
      s.parent.push_back(static_cast<std::int64_t>(ci) + 1);
      continue;
    }
    // exact: the 27 lattice points
    const auto lattice = transition_lattice(m, c);
    const SlotMask mask = slot_mask(m, c);
    std::array<std::uint32_t, 27> lat;
    lat.fill(0xffffffffu);
    for (int k = 0; k < 26; ++k)
      if (NodeId v = m.slot(c, k); v.is_valid()) {
        const auto r = ref::slot_rst(k);
        lat[lattice_index(r[0] + 1, r[1] + 1, r[2] + 1)] = index[v.idx()];
      }
    for (int li = 0; li < 27; ++li) {
      if (lat[li] != 0xffffffffu) continue;
      const int i = li % 3, j = (li / 3) % 3, k = li / 9;
      // the lattice point's slot, to share edge/face points between cells
      int slot = -1;
      for (int q = 8; q < 26; ++q) {
        const auto r = ref::slot_rst(q);
        if (r[0] == i - 1 && r[1] == j - 1 && r[2] == k - 1) slot = q;
      }
      std::uint32_t* shared = nullptr;
      if (slot >= 20) {
        auto [it, fresh] = new_face.try_emplace(face_key(m.face_corners(c, slot - 20)), 0u);
        if (!fresh) {
          lat[li] = it->second;
          continue;
        }
        shared = &it->second;
      } else if (slot >= 8) {
        const auto key = edge_key(cc[ref::kEdge[slot - 8][0]], cc[ref::kEdge[slot - 8][1]]);
        auto [it, fresh] = new_edge.try_emplace(key, 0u);
        if (!fresh) {
          lat[li] = it->second;
          continue;
        }
        shared = &it->second;
      }
      const std::uint32_t p = add_point(lattice[li]);
      if (shared) *shared = p;
      lat[li] = p;
      transition_shape(mask, i - 1.0, j - 1.0, k - 1.0, sv);
      NodeEquation eq{p, {}};
      for (int q = 0; q < 26; ++q)
        if ((mask & (1u << q)) && std::abs(sv.n[q]) > 1e-15)
          eq.terms.emplace_back(index[m.slot(c, q).idx()], sv.n[q]);
      s.equations.push_back(std::move(eq));
    }
    for (int o = 0; o < 8; ++o) {
      const int oi = o & 1, oj = (o >> 1) & 1, ok = (o >> 2) & 1;
      std::array<std::uint32_t, 8> h;
      for (int a = 0; a < 8; ++a) {
        const auto& rc = ref::kCornerRst[a];
        h[a] = lat[lattice_index(oi + (rc[0] + 1) / 2, oj + (rc[1] + 1) / 2,
                                 ok + (rc[2] + 1) / 2)];
      }
      s.hexes.push_back(h);
      s.materials.push_back(m.material(c));
      s.parent.push_back(static_cast<std::int64_t>(ci) + 1);
    }
  }
  if (!exact) {
    Hanging hg(m);
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (!used[v] || !hg.hangs(static_cast<std::uint32_t>(v))) continue;
      NodeEquation eq{index[v], {}};
      for (const auto& [q, w] : hg.resolved(static_cast<std::uint32_t>(v))) {
        TTHEX_CHECK(used[q], "hanging node parent is not an element corner");
        if (std::abs(w) > 1e-15) eq.terms.emplace_back(index[q], w);
      }
      dependent[index[v]] = 1;
      s.equations.push_back(std::move(eq));
    }
  }
  for (std::uint32_t i = 0; i < dependent.size(); ++i)
    if (dependent[i]) s.hanging.push_back(i);
  for (NodeId v : boundary_nodes(m)) {
    const std::uint32_t i = index[v.idx()];
    if (i != 0xffffffffu && !dependent[i]) s.boundary.push_back(i);
  }
  return s;
}

bool is_solver_extension(const std::string& e) {
  return e == ".inp" || e == ".k" || e == ".key" || e == ".exo" || e == ".e" || e == ".mesh";
}

void write_solver_mesh(const HexMesh& m, const std::string& path,
                       const SolverWriteOptions& opt) {
  const std::string e = extension(path);
  if (!is_solver_extension(e))
    throw InvalidInput(path + ": unknown solver format '" + e +
                       "' (use .inp, .k, .exo or .mesh)");
  HexMesh copy;
  const HexMesh* mp = &m;
  if (!m.has_adjacency()) {
    copy = m;
    copy.build_adjacency();
    mp = &copy;
  }
  const SolverMesh s = make_solver_mesh(*mp, opt.transition);
  if (e == ".inp") {
    write_inp(s, path, opt);
  } else if (e == ".k" || e == ".key") {
    write_k(s, path, opt);
  } else if (e == ".mesh") {
    write_medit(s, path);
  } else {
    write_exo(s, path);
  }
}

}  // namespace tthex
