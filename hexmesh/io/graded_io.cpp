// tthex -- the transition elements' slots in files that have no 8- to
// 26-node hex: checks of a slot row read from a file, and the .msh form
// (3-node lines on the split edges, 9-node quads on the split faces), which
// gmsh keeps when it saves the mesh again.
#include "core/reference_hex.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <algorithm>
#include <map>
#include <unordered_map>

namespace tthex::io {

bool has_transitions(const HexMesh& m) {
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
    if (m.is_alive(CellId(c)) && m.is_transition(CellId(c))) return true;
  return false;
}

std::string check_slot_row(const std::array<std::uint32_t, 8>& q,
                           const std::array<std::uint32_t, 18>& e) {
  for (int k = 0; k < 18; ++k) {
    if (e[k] == MeshContents::kNoPoint) continue;
    if (std::find(q.begin(), q.end(), e[k]) != q.end())
      return "slot " + std::to_string(k + 8) +
             " holds one of the hex's corners";
    for (int j = 0; j < k; ++j)
      if (e[j] == e[k])
        return "slots " + std::to_string(j + 8) + " and " +
               std::to_string(k + 8) + " hold the same node";
  }
  return {};
}

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (b < a) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

std::array<std::uint32_t, 4> face_key(const std::array<NodeId, 4>& q) {
  std::array<std::uint32_t, 4> k;
  for (int i = 0; i < 4; ++i) k[i] = q[i].idx();
  std::sort(k.begin(), k.end());
  return k;
}

std::string hex_name(std::size_t c) { return "hex " + std::to_string(c + 1); }
std::string node_name(NodeId v) {
  return v.is_valid() ? "node " + std::to_string(v.idx() + 1) : "none";
}

}  // namespace

std::string graded_elements(const HexMesh& m, GradedElements& out) {
  out = {};
  // the split edges and faces, from the transition elements
  struct Mid {
    NodeId mid;
    std::size_t cell;
  };
  std::unordered_map<std::uint64_t, Mid> edges;
  std::map<std::array<std::uint32_t, 4>, Mid> faces;
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c) || !m.is_transition(c)) continue;
    const auto& q = m.corners(c);
    for (int e = 0; e < 12; ++e)
      if (const NodeId v = m.slot(c, 8 + e); v.is_valid()) {
        const NodeId a = q[ref::kEdge[e][0]], b = q[ref::kEdge[e][1]];
        auto [it, fresh] =
            edges.try_emplace(edge_key(a.idx(), b.idx()), Mid{v, ci});
        if (fresh) out.lines.push_back({a, b, v});
      }
    for (int f = 0; f < 6; ++f)
      if (const NodeId v = m.slot(c, 20 + f); v.is_valid())
        if (faces.try_emplace(face_key(m.face_corners(c, f)), Mid{v, ci})
                .second) {
          const auto fc = m.face_corners(c, f);
          std::array<NodeId, 9> quad;
          for (int k = 0; k < 4; ++k) {
            quad[k] = fc[k];
            bool found = false;
            for (int e : ref::kFaceEdge[f]) {
              const NodeId a = q[ref::kEdge[e][0]], b = q[ref::kEdge[e][1]];
              if ((a == fc[k] && b == fc[(k + 1) % 4]) ||
                  (b == fc[k] && a == fc[(k + 1) % 4])) {
                quad[4 + k] = m.slot(c, 8 + e);
                found = quad[4 + k].is_valid();
              }
            }
            if (!found)
              return hex_name(ci) +
                     " has a midface node without the 4 midedge nodes of its "
                     "face";
          }
          quad[8] = v;
          out.quads.push_back(quad);
        }
  }
  // every hex on a split edge or face must hold the same node in its slot
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    const auto& q = m.corners(c);
    for (int e = 0; e < 12; ++e) {
      const NodeId a = q[ref::kEdge[e][0]], b = q[ref::kEdge[e][1]];
      auto it = edges.find(edge_key(a.idx(), b.idx()));
      if (it != edges.end() && it->second.mid != m.slot(c, 8 + e))
        return hex_name(it->second.cell) + " and " + hex_name(ci) +
               " share the edge " + node_name(a) + "-" + node_name(b) +
               " but not its midedge node (" + node_name(it->second.mid) +
               " vs " + node_name(m.slot(c, 8 + e)) + ")";
    }
    if (faces.empty()) continue;
    for (int f = 0; f < 6; ++f) {
      auto it = faces.find(face_key(m.face_corners(c, f)));
      if (it != faces.end() && it->second.mid != m.slot(c, 20 + f))
        return hex_name(it->second.cell) + " and " + hex_name(ci) +
               " share a face but not its midface node";
    }
  }
  return {};
}

void slots_from_graded(
    MeshContents& c, const std::vector<GradedLine>& lines,
    const std::vector<GradedQuad>& quads,
    const std::function<void(std::size_t, const std::string&)>& fail) {
  if (lines.empty() && quads.empty()) return;
  auto name = [&](std::uint32_t p) {
    return "node " +
           std::to_string(p < c.node_ids.size() ? c.node_ids[p] + 1 : p + 1);
  };
  std::unordered_map<std::uint64_t, std::size_t> edge;  // -> line
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i].nodes;
    if (l[0] == l[1] || l[2] == l[0] || l[2] == l[1])
      fail(lines[i].pos, "midedge line with a repeated node");
    auto [it, fresh] = edge.try_emplace(edge_key(l[0], l[1]), i);
    if (!fresh && lines[it->second].nodes[2] != l[2])
      fail(lines[i].pos,
           "two midedge lines on the edge " + name(l[0]) + "-" + name(l[1]));
  }
  std::map<std::array<std::uint32_t, 4>, std::size_t> face;  // -> quad
  for (std::size_t i = 0; i < quads.size(); ++i) {
    std::array<std::uint32_t, 4> k;
    std::copy(quads[i].nodes.begin(), quads[i].nodes.begin() + 4, k.begin());
    std::sort(k.begin(), k.end());
    if (std::adjacent_find(k.begin(), k.end()) != k.end())
      fail(quads[i].pos, "midface quad with a repeated corner");
    auto [it, fresh] = face.try_emplace(k, i);
    if (!fresh && quads[it->second].nodes[8] != quads[i].nodes[8])
      fail(quads[i].pos, "two midface quads on one face");
    for (int j = 0; j < 4; ++j) {
      const auto& n = quads[i].nodes;
      auto e = edge.find(edge_key(n[j], n[(j + 1) % 4]));
      if (e == edge.end() || lines[e->second].nodes[2] != n[4 + j])
        fail(quads[i].pos, "midface quad: the midedge node of its edge " +
                               name(n[j]) + "-" + name(n[(j + 1) % 4]) +
                               " is not the one of the midedge lines");
    }
  }
  std::vector<std::uint8_t> used_line(lines.size(), 0),
      used_quad(quads.size(), 0);
  for (std::size_t h = 0; h < c.hexes.size(); ++h) {
    const auto& q = c.hexes[h];
    std::array<std::uint32_t, 18> e;
    e.fill(MeshContents::kNoPoint);
    bool any = false;
    std::size_t pos = 0;
    for (int k = 0; k < 12; ++k) {
      auto it = edge.find(edge_key(q[ref::kEdge[k][0]], q[ref::kEdge[k][1]]));
      if (it == edge.end()) continue;
      e[k] = lines[it->second].nodes[2];
      used_line[it->second] = 1;
      pos = lines[it->second].pos;
      any = true;
    }
    for (int f = 0; f < 6; ++f) {
      std::array<std::uint32_t, 4> k;
      for (int i = 0; i < 4; ++i) k[i] = q[ref::kFace[f][i]];
      std::sort(k.begin(), k.end());
      auto it = face.find(k);
      if (it == face.end()) continue;
      e[12 + f] = quads[it->second].nodes[8];
      used_quad[it->second] = 1;
      pos = quads[it->second].pos;
      any = true;
    }
    if (!any) continue;
    const std::string err = check_slot_row(q, e);
    if (!err.empty())
      fail(pos, "hexahedron " + std::to_string(h + 1) + ": " + err);
    c.extra.emplace_back(static_cast<std::uint32_t>(h), e);
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (!used_line[i])
      fail(lines[i].pos, "midedge line " + name(lines[i].nodes[0]) + "-" +
                             name(lines[i].nodes[1]) +
                             " is on no hexahedron's edge");
  for (std::size_t i = 0; i < quads.size(); ++i)
    if (!used_quad[i])
      fail(quads[i].pos, "midface quad is on no hexahedron's face");
}

}  // namespace tthex::io
