// tthex -- the solver-mesh model shared by the .inp/.k/.exo/.mesh writers:
// checks, boundary nodes, hanging-node equations, exact lattice export.
#include "core/error.h"
#include "core/file_io.h"
#include "core/reference_hex.h"
#include "hexmesh/element/shape.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/fem/solver_io.h"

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
bool node_rst(const HexMesh& m, CellId c, NodeId v,
              std::array<double, 3>& out) {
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
void check_traces(const HexMesh& m, HalfFaceId master, const NcFace& nc,
                  SolverMeshCheck& r) {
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
        const double w[4] = {(1 - al) * (1 - be), al * (1 - be), al * be,
                             (1 - al) * be};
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
           hex_name(c) + " and the finer " + hex_name(sc) +
               " do not conform on face " + std::to_string(local_face(master)) +
               " of " + hex_name(c) +
               " (the coarse face's midedge/midface nodes do not match the "
               "finer faces; "
               "interpolation weights differ by " +
               std::to_string(worst) + ")");
  }
}

}  // namespace

SolverMeshCheck check_solver_mesh(const HexMesh& m, bool element_traces) {
  require_adjacency(m, "check_solver_mesh");
  SolverMeshCheck r;
  std::unordered_map<std::uint64_t, std::pair<NodeId, CellId>> edges;
  std::map<std::array<std::uint32_t, 4>, std::pair<NodeId, CellId>> faces;
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    const double dj = transition_min_detj(m, c);
    if (!(dj > 0))
      note(r, r.inverted,
           hex_name(c) + ": inverted (min det J " + std::to_string(dj) + ")");
    const SlotMask mask = slot_mask(m, c);
    if (!is_legal_slot_mask(mask))
      note(r, r.illegal_slots,
           hex_name(c) +
               ": a midface node without the 4 midedge nodes of its face");
    const auto& cc = m.corners(c);
    for (int e = 0; e < 12; ++e) {
      const NodeId mid = m.slot(c, 8 + e);
      const auto key = edge_key(cc[ref::kEdge[e][0]], cc[ref::kEdge[e][1]]);
      auto [it, fresh] = edges.try_emplace(key, mid, c);
      if (!fresh && it->second.first != mid)
        note(r, r.broken_grading,
             hex_name(it->second.second) + " and " + hex_name(c) +
                 " share the edge " + node_name(cc[ref::kEdge[e][0]]) + "-" +
                 node_name(cc[ref::kEdge[e][1]]) +
                 " but not its midedge node (" + node_name(it->second.first) +
                 " vs " + node_name(mid) + ")");
    }
    for (int f = 0; f < 6; ++f) {
      const NodeId mid = m.slot(c, 20 + f);
      auto [it, fresh] =
          faces.try_emplace(face_key(m.face_corners(c, f)), mid, c);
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
    const bool shape_ok =
        (nc.count == 4 && fm.is_valid()) || (nc.count == 2 && mids >= 2);
    if (!shape_ok)
      note(r, r.broken_grading,
           hex_name(c) + ": face " + std::to_string(lf) + " meets " +
               std::to_string(nc.count) + " finer faces but has " +
               std::to_string(mids) + " midedge and " +
               (fm.is_valid() ? "a" : "no") + " midface node");
    bool nodes_ok = true;
    for (int i = 0; i < nc.count; ++i)
      for (NodeId v : m.face_corners(nc.slaves[i]))
        if (!allowed.count(v.idx())) {
          nodes_ok = false;
          note(r, r.broken_grading,
               hex_name(cell_of(nc.slaves[i])) + ": " + node_name(v) +
                   " hangs on face " + std::to_string(lf) + " of " +
                   hex_name(c) + " but is not one of its slot nodes");
        }
    if (nodes_ok && element_traces) check_traces(m, h, nc, r);
  }
  // faces matched on one side only: the finer side's nodes hang free
  const NonConformity nonconf = find_nonconforming_faces(m);
  if (nonconf.coarse_faces) {
    note(r, r.broken_grading,
         "non-conforming (" + std::to_string(nonconf.faces) +
             " faces): " + nonconf.first);
    r.broken_grading += nonconf.coarse_faces - 1;
  }
  return r;
}

void require_solver_mesh(const HexMesh& m, const std::string& what,
                         bool element_traces) {
  require_adjacency(m, "require_solver_mesh");
  const SolverMeshCheck r = check_solver_mesh(m, element_traces);
  if (r.ok()) return;
  std::string msg = what + ": the mesh is not fit for a solver (" +
                    std::to_string(r.inverted) + " inverted, " +
                    std::to_string(r.illegal_slots) + " illegal slot sets, " +
                    std::to_string(r.broken_grading) + " broken 2:1 grading)";
  for (std::size_t i = 0; i < r.problems.size() && i < 10; ++i)
    msg += "; " + r.problems[i];
  throw TopologyError(msg);
}

std::vector<NodeId> boundary_nodes(const HexMesh& m) {
  require_adjacency(m, "boundary_nodes");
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

// Hanging-node equations for the constraints export, chains resolved
// through the parents HangingNodes chose (transition.h).
class Hanging {
 public:
  explicit Hanging(const HexMesh& m) : hn_(m) {}
  [[nodiscard]] bool hangs(std::uint32_t v) const {
    return hn_.hangs(NodeId(v));
  }
  //! v in terms of free nodes only. \throw TopologyError (staggered edges)
  const Terms& resolved(std::uint32_t v) {
    if (auto it = done_.find(v); it != done_.end()) return it->second;
    const SlotParents& ps = hn_.parents(NodeId(v));
    Terms cand;
    for (int k = 0; k < ps.count; ++k) cand[ps.node[k].idx()] += ps.weight();
    Terms out;
    for (const auto& [p, w] : cand) {
      if (!hangs(p)) {
        out[p] += w;
        continue;
      }
      for (const auto& [q, w2] : resolved(p)) out[q] += w * w2;
    }
    return done_.emplace(v, std::move(out)).first->second;
  }

 private:
  HangingNodes hn_;
  std::unordered_map<std::uint32_t, Terms> done_;
};

// make_solver_mesh()'s state and steps: the export's points (the nodes its
// elements use, in id order, then the lattice points that the exact export
// adds), whether each is dependent (tied by an equation), and the added
// edge and face points, shared by the cells around them.
class SolverMeshBuilder {
 public:
  SolverMeshBuilder(const HexMesh& m, bool exact) : m_(m), exact_(exact) {}

  SolverMesh build() {
    s_.material_names = m_.material_names();
    mark_used();
    number_nodes();
    for (std::size_t ci = 0; ci < m_.num_cell_slots(); ++ci) {
      const CellId c(ci);
      if (!m_.is_alive(c)) continue;
      if (!exact_ || !m_.is_transition(c)) {
        std::array<std::uint32_t, 8> h;
        for (int k = 0; k < 8; ++k) h[k] = index_[m_.corners(c)[k].idx()];
        add_hex(h, c);
        continue;
      }
      add_octants(c, exact_lattice(c));
    }
    if (!exact_) hanging_equations();
    hanging_and_boundary();
    return std::move(s_);
  }

 private:
  // nodes that elements of the export use
  void mark_used() {
    used_.assign(m_.num_node_slots(), 0);
    for (std::size_t ci = 0; ci < m_.num_cell_slots(); ++ci) {
      const CellId c(ci);
      if (!m_.is_alive(c)) continue;
      for (NodeId v : m_.corners(c)) used_[v.idx()] = 1;
      if (m_.is_transition(c)) {
        ++s_.transition_cells;
        if (exact_)
          for (int k = 8; k < 26; ++k)
            if (NodeId v = m_.slot(c, k); v.is_valid()) used_[v.idx()] = 1;
      }
    }
  }

  // the used nodes' points and labels (id + 1); added points are labelled
  // after the largest node id
  void number_nodes() {
    index_.assign(m_.num_node_slots(), 0xffffffffu);
    for (std::size_t v = 0; v < used_.size(); ++v) {
      next_label_ =
          std::max<std::int64_t>(next_label_, static_cast<std::int64_t>(v) + 2);
      if (!used_[v]) continue;
      index_[v] = static_cast<std::uint32_t>(s_.points.size());
      s_.points.push_back(m_.point(NodeId(v)));
      s_.labels.push_back(static_cast<std::int64_t>(v) + 1);
    }
    dependent_.assign(s_.points.size(), 0);
  }

  std::uint32_t add_point(const Point& p) {
    s_.points.push_back(p);
    s_.labels.push_back(next_label_++);
    dependent_.push_back(1);
    return static_cast<std::uint32_t>(s_.points.size() - 1);
  }

  void add_hex(const std::array<std::uint32_t, 8>& h, CellId c) {
    s_.hexes.push_back(h);
    s_.materials.push_back(m_.material(c));
    s_.parent.push_back(static_cast<std::int64_t>(c.idx()) + 1);
  }

  // exact: the 27 lattice points of transition element c, those without a
  // node added (shared with the cells around an edge or face) and tied to
  // c's nodes by the element's shape functions
  std::array<std::uint32_t, 27> exact_lattice(CellId c) {
    const auto lattice = transition_lattice(m_, c);
    const SlotMask mask = slot_mask(m_, c);
    std::array<std::uint32_t, 27> lat;
    lat.fill(0xffffffffu);
    for (int k = 0; k < 26; ++k)
      if (NodeId v = m_.slot(c, k); v.is_valid()) {
        const auto r = ref::slot_rst(k);
        lat[lattice_index(r[0] + 1, r[1] + 1, r[2] + 1)] = index_[v.idx()];
      }
    for (int li = 0; li < 27; ++li) {
      if (lat[li] != 0xffffffffu) continue;
      const int i = li % 3, j = (li / 3) % 3, k = li / 9;
      std::uint32_t* shared = nullptr;
      if (shared_point(c, i, j, k, lat[li], shared)) continue;
      const std::uint32_t p = add_point(lattice[li]);
      if (shared) *shared = p;
      lat[li] = p;
      transition_shape(mask, i - 1.0, j - 1.0, k - 1.0, sv_);
      NodeEquation eq{p, {}};
      for (int q = 0; q < 26; ++q)
        if ((mask & (1u << q)) && std::abs(sv_.n[q]) > 1e-15)
          eq.terms.emplace_back(index_[m_.slot(c, q).idx()], sv_.n[q]);
      s_.equations.push_back(std::move(eq));
    }
    return lat;
  }

  // The lattice point (i, j, k) of c on an edge or face: true with its
  // point in `at` when a neighbour added it already; else false, and
  // `shared` is where to record the point (null inside the element).
  bool shared_point(CellId c, int i, int j, int k, std::uint32_t& at,
                    std::uint32_t*& shared) {
    const auto& cc = m_.corners(c);
    // the lattice point's slot, to share edge/face points between cells
    int slot = -1;
    for (int q = 8; q < 26; ++q) {
      const auto r = ref::slot_rst(q);
      if (r[0] == i - 1 && r[1] == j - 1 && r[2] == k - 1) slot = q;
    }
    if (slot >= 20) {
      auto [it, fresh] =
          new_face_.try_emplace(face_key(m_.face_corners(c, slot - 20)), 0u);
      if (!fresh) {
        at = it->second;
        return true;
      }
      shared = &it->second;
    } else if (slot >= 8) {
      const auto key =
          edge_key(cc[ref::kEdge[slot - 8][0]], cc[ref::kEdge[slot - 8][1]]);
      auto [it, fresh] = new_edge_.try_emplace(key, 0u);
      if (!fresh) {
        at = it->second;
        return true;
      }
      shared = &it->second;
    }
    return false;
  }

  // the 8 octants of c as C8 hexes
  void add_octants(CellId c, const std::array<std::uint32_t, 27>& lat) {
    for (int o = 0; o < 8; ++o) {
      const int oi = o & 1, oj = (o >> 1) & 1, ok = (o >> 2) & 1;
      std::array<std::uint32_t, 8> h;
      for (int a = 0; a < 8; ++a) {
        const auto& rc = ref::kCornerRst[a];
        h[a] = lat[lattice_index(oi + (rc[0] + 1) / 2, oj + (rc[1] + 1) / 2,
                                 ok + (rc[2] + 1) / 2)];
      }
      add_hex(h, c);
    }
  }

  // constraints: every hanging node tied to the free nodes
  void hanging_equations() {
    Hanging hg(m_);
    for (std::size_t v = 0; v < used_.size(); ++v) {
      if (!used_[v] || !hg.hangs(static_cast<std::uint32_t>(v))) continue;
      NodeEquation eq{index_[v], {}};
      for (const auto& [q, w] : hg.resolved(static_cast<std::uint32_t>(v))) {
        TTHEX_CHECK(used_[q], "hanging node parent is not an element corner");
        if (std::abs(w) > 1e-15) eq.terms.emplace_back(index_[q], w);
      }
      dependent_[index_[v]] = 1;
      s_.equations.push_back(std::move(eq));
    }
  }

  void hanging_and_boundary() {
    for (std::uint32_t i = 0; i < dependent_.size(); ++i)
      if (dependent_[i]) s_.hanging.push_back(i);
    for (NodeId v : boundary_nodes(m_)) {
      const std::uint32_t i = index_[v.idx()];
      if (i != 0xffffffffu && !dependent_[i]) s_.boundary.push_back(i);
    }
  }

  const HexMesh& m_;
  const bool exact_;
  SolverMesh s_;
  std::vector<std::uint8_t> used_;
  std::vector<std::uint32_t> index_;  // mesh node -> point, or 0xffffffff
  std::int64_t next_label_ = 1;
  std::vector<std::uint8_t> dependent_;
  std::unordered_map<std::uint64_t, std::uint32_t> new_edge_;
  std::map<std::array<std::uint32_t, 4>, std::uint32_t> new_face_;
  ShapeValues sv_;
};

}  // namespace

namespace {

// An equation u_h = mean of the parents' u reproduces a linear field only
// when node h is at its parents' mean. A --no-shift coarsening leaves the
// hanging nodes where dicing put them: tied there, CalculiX's patch test
// on such a cube was off by 12 % (tests/cli/ccx_patch.py). The exact export
// models those elements as they are.
void require_nodes_at_their_parents(const HexMesh& m) {
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c) || !m.is_transition(c)) continue;
    for (int s = ref::kFirstMidEdge; s < ref::kSlots; ++s) {
      const NodeId h = m.slot(c, s);
      if (!h.is_valid()) continue;
      const SlotParents p = slot_parents(m.corners(c), s);
      const Point at = hanging_position(m, p);
      double size = 0;
      for (int i = 0; i < p.count; ++i)
        size = std::max(size, (m.point(p.node[i]) - at).norm());
      const double off = (m.point(h) - at).norm();
      if (off > 1e-9 * size)
        throw InvalidInput(
            "solver export (constraints): " + node_name(h) + " of " +
            hex_name(c) + " lies " + std::to_string(off / size) +
            " of its parents' spread off their midpoint (a --no-shift "
            "coarsening leaves hanging nodes where dicing put them); tied "
            "there by equations, not even a linear field is reproduced: use "
            "--transition exact");
    }
  }
}

}  // namespace

SolverMesh make_solver_mesh(const HexMesh& m, TransitionExport mode) {
  require_adjacency(m, "make_solver_mesh");
  if (mode == TransitionExport::Constraints) require_nodes_at_their_parents(m);
  require_solver_mesh(
      m,
      std::string("solver export (") +
          (mode == TransitionExport::Exact ? "exact" : "constraints") + ")",
      mode == TransitionExport::Exact);
  return SolverMeshBuilder(m, mode == TransitionExport::Exact).build();
}

bool is_solver_extension(const std::string& e) {
  return e == ".inp" || e == ".k" || e == ".key" || e == ".exo" || e == ".e" ||
         e == ".mesh";
}

void write_solver_mesh(const HexMesh& m, const std::string& path,
                       const SolverWriteOptions& opt) {
  const std::string e = extension(path);
  if (!is_solver_extension(e))
    throw InvalidInput(path + ": unknown solver format '" + e +
                       "' (use .inp, .k, .exo or .mesh)");
  require_adjacency(m, "write_solver_mesh");
  const SolverMesh s = make_solver_mesh(m, opt.transition);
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
