#include "core/hex_mesh.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>
#include <cassert>
#include <optional>
#include <sstream>
#include <tuple>

namespace tthex {

// ---- journal ----------------------------------------------------------------

struct HexMesh::Journal {
  struct CellSave {
    CellId id;
    HexCorners corners;
    int material;
    std::uint8_t alive;
    std::array<NodeId, 18> extra;
  };
  std::vector<std::pair<NodeId, Point>> points;
  std::vector<std::pair<NodeId, std::uint8_t>> node_alive;
  std::vector<CellSave> cells;
  std::vector<std::tuple<HalfFaceId, HalfFaceId, std::uint8_t>> hfs;
  std::vector<std::pair<std::uint32_t, std::optional<NcFace>>> ncs;
  // incidence lists saved back to back in inc_cells
  struct IncSave {
    NodeId v;
    std::uint32_t off, len;
  };
  std::vector<IncSave> incidence;
  std::vector<CellId> inc_cells;
  // An edit touches a few dozen entries: small sorted-free vectors beat
  // hash maps here.
  struct Seen {
    std::vector<std::uint32_t> ids;
    bool insert(std::uint32_t id) {
      for (std::uint32_t x : ids)
        if (x == id) return false;
      ids.push_back(id);
      return true;
    }
  };
  Seen seen_point, seen_node, seen_cell, seen_hf, seen_nc, seen_inc;
  std::size_t live_nodes = 0, live_cells = 0, n_nodes = 0, n_cells = 0;
  //! Empties every record, keeping the capacity (a journal is reused).
  void clear() {
    points.clear();
    node_alive.clear();
    cells.clear();
    hfs.clear();
    ncs.clear();
    incidence.clear();
    inc_cells.clear();
    for (Seen* s :
         {&seen_point, &seen_node, &seen_cell, &seen_hf, &seen_nc, &seen_inc})
      s->ids.clear();
  }
};

HexMesh::HexMesh() = default;
HexMesh::~HexMesh() = default;
HexMesh::HexMesh(HexMesh&&) noexcept = default;
HexMesh& HexMesh::operator=(HexMesh&&) noexcept = default;
HexMesh::HexMesh(const HexMesh& o)
    : points_(o.points_),
      node_alive_(o.node_alive_),
      live_nodes_(o.live_nodes_),
      corners_(o.corners_),
      material_(o.material_),
      cell_alive_(o.cell_alive_),
      transition_(o.transition_),
      extra_(o.extra_),
      free_extra_(o.free_extra_),
      live_cells_(o.live_cells_),
      material_names_(o.material_names_),
      inc_offset_(o.inc_offset_),
      inc_count_(o.inc_count_),
      inc_cells_(o.inc_cells_),
      inc_overflow_(o.inc_overflow_),
      hf_opposite_(o.hf_opposite_),
      hf_orient_(o.hf_orient_),
      nc_faces_(o.nc_faces_) {}
HexMesh& HexMesh::operator=(const HexMesh& o) {
  if (this != &o) {
    HexMesh tmp(o);
    *this = std::move(tmp);
  }
  return *this;
}

void HexMesh::begin_edit() {
  assert(!journal_);
  if (spare_) {
    journal_ = std::move(spare_);
    journal_->clear();
  } else {
    journal_ = std::make_unique<Journal>();
  }
  journal_->live_nodes = live_nodes_;
  journal_->live_cells = live_cells_;
  journal_->n_nodes = points_.size();
  journal_->n_cells = corners_.size();
}

void HexMesh::commit_edit() { spare_ = std::move(journal_); }

void HexMesh::log_point(NodeId v) {
  if (journal_->seen_point.insert(v.idx()))
    journal_->points.emplace_back(v, points_[v.idx()]);
}
void HexMesh::log_node_alive(NodeId v) {
  if (journal_->seen_node.insert(v.idx()))
    journal_->node_alive.emplace_back(v, node_alive_[v.idx()]);
}
void HexMesh::log_cell(CellId c) {
  if (!journal_->seen_cell.insert(c.idx())) return;
  Journal::CellSave s{
      c, corners_[c.idx()], material_[c.idx()], cell_alive_[c.idx()], {}};
  for (int k = 8; k < 26; ++k) s.extra[k - 8] = slot(c, k);
  journal_->cells.push_back(s);
}
void HexMesh::log_hf(HalfFaceId h) {
  if (journal_->seen_hf.insert(h.idx()))
    journal_->hfs.emplace_back(h, hf_opposite_[h.idx()], hf_orient_[h.idx()]);
}
void HexMesh::log_nc(HalfFaceId m) {
  if (!journal_->seen_nc.insert(m.idx())) return;
  auto it = nc_faces_.find(m.idx());
  journal_->ncs.emplace_back(m.idx(), it == nc_faces_.end()
                                          ? std::nullopt
                                          : std::optional<NcFace>(it->second));
}
void HexMesh::log_incidence(NodeId v) {
  if (!journal_->seen_inc.insert(v.idx())) return;
  auto l = cells_of(v);
  auto& j = *journal_;
  j.incidence.push_back({v, static_cast<std::uint32_t>(j.inc_cells.size()),
                         static_cast<std::uint32_t>(l.size())});
  j.inc_cells.insert(j.inc_cells.end(), l.begin(), l.end());
}

void HexMesh::set_incident_list(NodeId v, std::span<const CellId> list) {
  inc_overflow_.erase(v.idx());
  if (v.idx() < inc_count_.size() &&
      inc_offset_[v.idx()] + list.size() <= inc_offset_[v.idx() + 1]) {
    std::copy(list.begin(), list.end(),
              inc_cells_.begin() + inc_offset_[v.idx()]);
    inc_count_[v.idx()] = static_cast<std::uint32_t>(list.size());
  } else {
    if (v.idx() < inc_count_.size()) inc_count_[v.idx()] = 0;
    inc_overflow_[v.idx()].assign(list.begin(), list.end());
  }
}

void HexMesh::rollback_edit() {
  assert(journal_);
  std::unique_ptr<Journal> j = std::move(journal_);  // stop journaling
  assert(points_.size() == j->n_nodes && corners_.size() == j->n_cells);
  for (auto it = j->incidence.rbegin(); it != j->incidence.rend(); ++it)
    set_incident_list(
        it->v, std::span<const CellId>(j->inc_cells.data() + it->off, it->len));
  for (auto it = j->ncs.rbegin(); it != j->ncs.rend(); ++it) {
    if (it->second)
      nc_faces_[it->first] = *it->second;
    else
      nc_faces_.erase(it->first);
  }
  for (auto it = j->hfs.rbegin(); it != j->hfs.rend(); ++it) {
    hf_opposite_[std::get<0>(*it).idx()] = std::get<1>(*it);
    hf_orient_[std::get<0>(*it).idx()] = std::get<2>(*it);
  }
  for (auto it = j->cells.rbegin(); it != j->cells.rend(); ++it) {
    const CellId c = it->id;
    corners_[c.idx()] = it->corners;
    material_[c.idx()] = it->material;
    cell_alive_[c.idx()] = it->alive;
    for (int k = 8; k < 26; ++k) set_slot(c, k, it->extra[k - 8]);
  }
  for (auto it = j->node_alive.rbegin(); it != j->node_alive.rend(); ++it)
    node_alive_[it->first.idx()] = it->second;
  for (auto it = j->points.rbegin(); it != j->points.rend(); ++it)
    points_[it->first.idx()] = it->second;
  live_nodes_ = j->live_nodes;
  live_cells_ = j->live_cells;
  spare_ = std::move(j);
}

NodeId HexMesh::add_node(const Point& p) {
  assert(!journal_);
  points_.push_back(p);
  node_alive_.push_back(1);
  ++live_nodes_;
  return NodeId(points_.size() - 1);
}

void HexMesh::remove_node(NodeId v) {
  if (journal_) log_node_alive(v);
  if (node_alive_[v.idx()]) {
    node_alive_[v.idx()] = 0;
    --live_nodes_;
  }
}

void HexMesh::reserve(std::size_t nodes, std::size_t cells) {
  points_.reserve(nodes);
  node_alive_.reserve(nodes);
  corners_.reserve(cells);
  material_.reserve(cells);
  cell_alive_.reserve(cells);
  transition_.reserve(cells);
}

CellId HexMesh::add_hex(const HexCorners& c, int material) {
  assert(!journal_);
  corners_.push_back(c);
  material_.push_back(material);
  cell_alive_.push_back(1);
  transition_.push_back(kNone);
  ++live_cells_;
  if (!hf_opposite_.empty()) {
    hf_opposite_.resize(hf_opposite_.size() + 6, HalfFaceId());
    hf_orient_.resize(hf_orient_.size() + 6, 0);
  }
  return CellId(corners_.size() - 1);
}

void HexMesh::remove_cell(CellId c) {
  if (journal_) log_cell(c);
  if (cell_alive_[c.idx()]) {
    cell_alive_[c.idx()] = 0;
    --live_cells_;
  }
}

HexPoints HexMesh::cell_points(CellId c) const {
  HexPoints x;
  const auto& q = corners_[c.idx()];
  for (int a = 0; a < 8; ++a) x[a] = points_[q[a].idx()];
  return x;
}

void HexMesh::set_slot(CellId c, int s, NodeId v) {
  assert(s >= 8 && s < 26);
  if (journal_) log_cell(c);
  std::uint32_t& t = transition_[c.idx()];
  if (t == kNone) {
    if (!v.is_valid()) return;
    if (!free_extra_.empty()) {
      t = free_extra_.back();
      free_extra_.pop_back();
      extra_[t].fill(NodeId());
    } else {
      t = static_cast<std::uint32_t>(extra_.size());
      extra_.emplace_back();
      extra_.back().fill(NodeId());
    }
  }
  extra_[t][s - 8] = v;
  if (!v.is_valid()) {
    const bool empty = std::none_of(extra_[t].begin(), extra_[t].end(),
                                    [](NodeId n) { return n.is_valid(); });
    if (empty) {
      free_extra_.push_back(t);
      t = kNone;
    }
  }
}

int HexMesh::num_slots_used(CellId c) const {
  const std::uint32_t t = transition_[c.idx()];
  if (t == kNone) return 8;
  return 8 +
         static_cast<int>(std::count_if(extra_[t].begin(), extra_[t].end(),
                                        [](NodeId n) { return n.is_valid(); }));
}

std::array<NodeId, 4> HexMesh::face_corners(CellId c, int lf) const {
  const auto& q = corners_[c.idx()];
  const auto& f = ref::kFace[lf];
  return {q[f[0]], q[f[1]], q[f[2]], q[f[3]]};
}

bool HexMesh::is_slave(HalfFaceId h) const {
  const HalfFaceId o = opposite(h);
  return o.is_valid() && is_master(o);
}

const NcFace* HexMesh::nc_face(HalfFaceId master) const {
  if (!is_master(master)) return nullptr;
  auto it = nc_faces_.find(master.idx());
  return it == nc_faces_.end() ? nullptr : &it->second;
}

// ---- incidence ------------------------------------------------------------

void HexMesh::build_incidence() {
  const std::size_t nv = points_.size();
  inc_count_.assign(nv, 0);
  inc_offset_.assign(nv + 1, 0);
  inc_overflow_.clear();
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    if (!cell_alive_[c]) continue;
    for (int s = 0; s < 26; ++s) {
      const NodeId v = slot(CellId(c), s);
      if (v.is_valid()) {
        if (v.idx() >= nv)
          throw TopologyError("hex " + std::to_string(c + 1) +
                              " references missing node " +
                              std::to_string(v.idx() + 1));
        ++inc_offset_[v.idx() + 1];
      }
      if (s == 7 && transition_[c] == kNone) break;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) inc_offset_[v + 1] += inc_offset_[v];
  inc_cells_.assign(inc_offset_[nv], CellId());
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    if (!cell_alive_[c]) continue;
    for (int s = 0; s < 26; ++s) {
      const NodeId v = slot(CellId(c), s);
      if (v.is_valid())
        inc_cells_[inc_offset_[v.idx()] + inc_count_[v.idx()]++] = CellId(c);
      if (s == 7 && transition_[c] == kNone) break;
    }
  }
}

std::span<const CellId> HexMesh::cells_of(NodeId v) const {
  if (!inc_overflow_.empty()) {
    auto it = inc_overflow_.find(v.idx());
    if (it != inc_overflow_.end()) return it->second;
  }
  if (v.idx() >= inc_count_.size()) return {};
  return {inc_cells_.data() + inc_offset_[v.idx()], inc_count_[v.idx()]};
}

void HexMesh::add_incident(NodeId v, CellId c) {
  if (journal_) log_incidence(v);
  auto it = inc_overflow_.find(v.idx());
  if (it != inc_overflow_.end()) {
    it->second.push_back(c);
    return;
  }
  if (v.idx() < inc_count_.size() &&
      inc_offset_[v.idx()] + inc_count_[v.idx()] < inc_offset_[v.idx() + 1]) {
    inc_cells_[inc_offset_[v.idx()] + inc_count_[v.idx()]++] = c;
    return;
  }
  auto cur = cells_of(v);
  std::vector<CellId> list(cur.begin(), cur.end());
  list.push_back(c);
  inc_overflow_[v.idx()] = std::move(list);
}

void HexMesh::remove_incident(NodeId v, CellId c) {
  if (journal_) log_incidence(v);
  auto it = inc_overflow_.find(v.idx());
  if (it != inc_overflow_.end()) {
    auto& l = it->second;
    l.erase(std::remove(l.begin(), l.end(), c), l.end());
    return;
  }
  if (v.idx() >= inc_count_.size()) return;
  CellId* b = inc_cells_.data() + inc_offset_[v.idx()];
  CellId* e = b + inc_count_[v.idx()];
  CellId* ne = std::remove(b, e, c);
  inc_count_[v.idx()] = static_cast<std::uint32_t>(ne - b);
}

void HexMesh::replace_incident(NodeId v, CellId from, CellId to) {
  if (journal_) log_incidence(v);
  auto cur = cells_of(v);
  const bool has_to = std::find(cur.begin(), cur.end(), to) != cur.end();
  if (has_to) {
    remove_incident(v, from);
    return;
  }
  auto it = inc_overflow_.find(v.idx());
  if (it != inc_overflow_.end()) {
    std::replace(it->second.begin(), it->second.end(), from, to);
    return;
  }
  if (v.idx() >= inc_count_.size()) return;
  CellId* b = inc_cells_.data() + inc_offset_[v.idx()];
  std::replace(b, b + inc_count_[v.idx()], from, to);
}

// ---- adjacency ------------------------------------------------------------

namespace {

std::array<NodeId, 4> sorted(std::array<NodeId, 4> q) {
  std::sort(q.begin(), q.end());
  return q;
}

// Bit k set when corner k is on face lf.
constexpr auto kFaceMask = [] {
  std::array<unsigned, 6> m{};
  for (int lf = 0; lf < 6; ++lf)
    for (int k : ref::kFace[lf]) m[lf] |= 1u << k;
  return m;
}();

}  // namespace

HalfFaceId HexMesh::find_face(const std::array<NodeId, 4>& q,
                              CellId except) const {
  // candidates: the cells of the face node with the fewest cells, filtered
  // by the diagonal node before the full comparison
  int best = 0;
  std::size_t bc = cells_of(q[0]).size();
  for (int i = 1; i < 4; ++i) {
    const std::size_t n = cells_of(q[i]).size();
    if (n < bc) {
      bc = n;
      best = i;
    }
  }
  const NodeId diag = q[(best + 2) % 4];
  const auto key = sorted(q);
  for (CellId d : cells_of(q[best])) {
    if (d == except || !cell_alive_[d.idx()]) continue;
    const HexCorners& dc = corners_[d.idx()];
    if (std::find(dc.begin(), dc.end(), diag) == dc.end()) continue;
    // d's corners that are nodes of q: a face can match only when all 4 of
    // its corners are (a filter; the sorted comparison decides)
    unsigned in_q = 0;
    for (int k = 0; k < 8; ++k)
      if (dc[k] == q[0] || dc[k] == q[1] || dc[k] == q[2] || dc[k] == q[3])
        in_q |= 1u << k;
    for (int lf = 0; lf < 6; ++lf)
      if ((in_q & kFaceMask[lf]) == kFaceMask[lf] &&
          sorted(face_corners(d, lf)) == key)
        return half_face(d, lf);
  }
  return HalfFaceId();
}

void HexMesh::link(HalfFaceId a, HalfFaceId b) {
  if (journal_) {
    log_hf(a);
    log_hf(b);
  }
  hf_opposite_[a.idx()] = b;
  hf_opposite_[b.idx()] = a;
  const auto fa = face_corners(a);
  const auto fb = face_corners(b);
  auto orient = [](const std::array<NodeId, 4>& x,
                   const std::array<NodeId, 4>& y) {
    int k = 0;
    while (k < 4 && y[k] != x[0]) ++k;
    if (k == 4) return std::uint8_t(0xff);
    const bool reversed = y[(k + 1) % 4] == x[3];
    return static_cast<std::uint8_t>(k | (reversed ? 4 : 0));
  };
  hf_orient_[a.idx()] = orient(fa, fb);
  hf_orient_[b.idx()] = orient(fb, fa);
}

void HexMesh::set_boundary(HalfFaceId h) {
  if (journal_) log_hf(h);
  hf_opposite_[h.idx()] = HalfFaceId();
  hf_orient_[h.idx()] = 0;
}

void HexMesh::set_nc(HalfFaceId master, const NcFace& f) {
  if (journal_) {
    log_nc(master);
    log_hf(master);
    for (int i = 0; i < f.count; ++i) log_hf(f.slaves[i]);
  }
  nc_faces_[master.idx()] = f;
  hf_opposite_[master.idx()] = HalfFaceId(kMasterMark);
  for (int i = 0; i < f.count; ++i) hf_opposite_[f.slaves[i].idx()] = master;
}

void HexMesh::clear_nc(HalfFaceId master) {
  if (journal_) {
    log_nc(master);
    log_hf(master);
  }
  nc_faces_.erase(master.idx());
  hf_opposite_[master.idx()] = HalfFaceId();
}

namespace {

bool contains(const HexCorners& q, NodeId v) {
  for (NodeId x : q)
    if (x == v) return true;
  return false;
}

}  // namespace

void HexMesh::build_adjacency() {
  build_incidence();
  const std::size_t nh = corners_.size() * 6;
  hf_opposite_.assign(nh, HalfFaceId());
  hf_orient_.assign(nh, 0);
  nc_faces_.clear();
  std::vector<std::uint8_t> matched(nh, 0);
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    if (!cell_alive_[c]) continue;
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(CellId(c), lf);
      if (matched[h.idx()]) continue;
      const auto q = face_corners(h);
      // Candidates: the cells of the face node with the fewest cells; a
      // cheap filter on a second node before the full comparison.
      int best = 0, second = 1;
      std::uint32_t bc = inc_count_[q[0].idx()];
      for (int i = 1; i < 4; ++i)
        if (inc_count_[q[i].idx()] < bc) {
          bc = inc_count_[q[i].idx()];
          best = i;
        }
      second = (best + 2) % 4;  // the diagonal node
      const auto key = sorted(q);
      int found = 0;
      HalfFaceId other;
      for (CellId d : cells_of(q[best])) {
        if (d.idx() == c || !cell_alive_[d.idx()]) continue;
        const HexCorners& dc = corners_[d.idx()];
        if (!contains(dc, q[second])) continue;
        for (int lf2 = 0; lf2 < 6; ++lf2)
          if (sorted(face_corners(d, lf2)) == key) {
            ++found;
            other = half_face(d, lf2);
          }
      }
      if (found > 1)
        throw TopologyError("face (" + std::to_string(key[0].idx() + 1) + "," +
                            std::to_string(key[1].idx() + 1) + "," +
                            std::to_string(key[2].idx() + 1) + "," +
                            std::to_string(key[3].idx() + 1) + ") of hex " +
                            std::to_string(c + 1) + " is shared by " +
                            std::to_string(found + 1) + " hexes");
      if (found == 1) {
        if (matched[other.idx()])
          throw TopologyError("hex " + std::to_string(c + 1) +
                              " has a face matched twice");
        link(h, other);
        matched[h.idx()] = matched[other.idx()] = 1;
      }
    }
  }
  if (!extra_.empty()) match_graded_faces(matched);
}

HexMesh::SubFaces HexMesh::sub_faces(CellId cc, int lf) const {
  SubFaces out;
  if (transition_[cc.idx()] == kNone) return out;
  const auto q = face_corners(cc, lf);
  std::array<NodeId, 4> m;
  for (int i = 0; i < 4; ++i) m[i] = slot(cc, 8 + ref::kFaceEdge[lf][i]);
  const NodeId f = slot(cc, 20 + lf);
  auto add = [&out](std::initializer_list<std::array<NodeId, 4>> faces) {
    SubFaces::Split& s = out.splits[out.count++];
    for (const auto& x : faces) s.faces[s.count++] = x;
  };
  if (f.is_valid()) {
    if (m[0].is_valid() && m[1].is_valid() && m[2].is_valid() &&
        m[3].is_valid())
      add({{q[0], m[0], f, m[3]},
           {q[1], m[1], f, m[0]},
           {q[2], m[2], f, m[1]},
           {q[3], m[3], f, m[2]}});
    return out;
  }
  if (m[0].is_valid() && m[2].is_valid())
    add({{q[0], m[0], m[2], q[3]}, {m[0], q[1], q[2], m[2]}});
  if (m[1].is_valid() && m[3].is_valid())
    add({{q[0], q[1], m[1], m[3]}, {m[3], m[1], q[2], q[3]}});
  return out;
}

bool HexMesh::legal_master_pattern(CellId c, int lf) const {
  bool m[4];
  for (int i = 0; i < 4; ++i)
    m[i] = slot(c, 8 + ref::kFaceEdge[lf][i]).is_valid();
  const bool f = slot(c, 20 + lf).is_valid();
  if (f) return m[0] && m[1] && m[2] && m[3];
  return (m[0] && m[2] && !m[1] && !m[3]) || (m[1] && m[3] && !m[0] && !m[2]);
}

void HexMesh::match_graded_faces(std::vector<std::uint8_t>& matched) {
  for (std::size_t c = 0; c < corners_.size(); ++c) {
    if (!cell_alive_[c] || transition_[c] == kNone) continue;
    const CellId cc(c);
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(cc, lf);
      if (matched[h.idx()]) continue;
      const SubFaces sub = sub_faces(cc, lf);
      for (int k = 0; k < sub.count; ++k) {
        const SubFaces::Split& split = sub.splits[k];
        NcFace nc;
        for (int i = 0; i < split.count; ++i) {
          const HalfFaceId g = find_face(split.faces[i], cc);
          if (!g.is_valid() || matched[g.idx()]) break;
          nc.slaves[nc.count++] = g;
        }
        if (nc.count != split.count) continue;
        set_nc(h, nc);
        matched[h.idx()] = 1;
        for (int i = 0; i < nc.count; ++i) matched[nc.slaves[i].idx()] = 1;
        break;
      }
    }
  }
}

void HexMesh::relink_cells(const std::vector<CellId>& cells) {
  // 1. the faces involved: the cells' faces and their current partners
  // (scratch kept from call to call: this runs once per trial merge)
  thread_local std::vector<HalfFaceId> faces;
  faces.clear();
  auto add = [](HalfFaceId h) {
    if (std::find(faces.begin(), faces.end(), h) == faces.end())
      faces.push_back(h);
  };
  for (CellId c : cells)
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      add(h);
      if (const NcFace* nc = nc_face(h)) {
        for (int i = 0; i < nc->count; ++i) add(nc->slaves[i]);
        continue;
      }
      const HalfFaceId o = opposite(h);
      if (!o.is_valid()) continue;
      add(o);
      if (const NcFace* nc = nc_face(o))  // h is a slave: its siblings too
        for (int i = 0; i < nc->count; ++i) add(nc->slaves[i]);
    }
  // 2. unlink them
  for (HalfFaceId h : faces) {
    if (is_master(h)) clear_nc(h);
    set_boundary(h);
  }
  thread_local std::vector<std::uint32_t> matched_ids;  // a few dozen faces
  matched_ids.clear();
  auto is_matched = [&](HalfFaceId g) {
    return std::find(matched_ids.begin(), matched_ids.end(), g.idx()) !=
           matched_ids.end();
  };
  auto free_face = [&](HalfFaceId g) {
    return !is_matched(g) && !hf_opposite_[g.idx()].is_valid();
  };
  // 3. conforming matches
  for (HalfFaceId h : faces) {
    const CellId c = cell_of(h);
    if (!cell_alive_[c.idx()] || is_matched(h)) continue;
    const HalfFaceId g = find_face(face_corners(h), c);
    if (g.is_valid() && free_face(g)) {
      link(h, g);
      matched_ids.push_back(h.idx());
      matched_ids.push_back(g.idx());
    }
  }
  // 4. graded faces, as master
  for (HalfFaceId h : faces) {
    const CellId c = cell_of(h);
    if (!cell_alive_[c.idx()] || is_matched(h)) continue;
    const SubFaces sub = sub_faces(c, local_face(h));
    for (int k = 0; k < sub.count; ++k) {
      const SubFaces::Split& split = sub.splits[k];
      NcFace nc;
      for (int i = 0; i < split.count; ++i) {
        const HalfFaceId g = find_face(split.faces[i], c);
        if (!g.is_valid() || !free_face(g)) break;
        nc.slaves[nc.count++] = g;
      }
      if (nc.count != split.count) continue;
      set_nc(h, nc);
      matched_ids.push_back(h.idx());
      for (int i = 0; i < nc.count; ++i)
        matched_ids.push_back(nc.slaves[i].idx());
      break;
    }
  }
}

// ---- checker ----------------------------------------------------------------

namespace {

// Checks cells [begin, end) into r; marks used nodes.
void check_cells(const HexMesh& m, std::size_t begin, std::size_t end,
                 TopologyReport& r) {
  auto problem = [&r](const std::string& s) {
    if (r.problems.size() < 20) r.problems.push_back(s);
  };
  const std::size_t nv = m.num_node_slots();
  for (std::size_t ci = begin; ci < end; ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    ++r.cells;
    bool nodes_ok = true;
    for (int s = 0; s < 26; ++s) {
      const NodeId v = m.slot(c, s);
      if (!v.is_valid()) {
        if (s < 8) nodes_ok = false;
        continue;
      }
      if (v.idx() >= nv || !m.is_alive(v)) {
        nodes_ok = false;
        continue;
      }
      if (s == 7 && !m.is_transition(c)) break;
    }
    auto q = m.corners(c);
    std::sort(q.begin(), q.end());
    if (std::adjacent_find(q.begin(), q.end()) != q.end()) nodes_ok = false;
    if (!nodes_ok) {
      ++r.bad_nodes;
      problem("hex " + std::to_string(ci + 1) +
              " has a missing, dead or repeated node");
      continue;
    }
    const Scalar d = min_detj_centroid_gauss(m.cell_points(c));
    if (!(d > 0)) {
      ++r.inverted;
      std::ostringstream os;
      os << "hex " << ci + 1 << " is inverted (min det J " << d << ")";
      problem(os.str());
    }
    for (int lf = 0; lf < 6; ++lf) {
      const HalfFaceId h = half_face(c, lf);
      if (m.is_master(h)) {
        ++r.graded_faces;
        if (!m.legal_master_pattern(c, lf)) {
          ++r.nonreciprocal;
          problem("graded face " + std::to_string(lf) + " of hex " +
                  std::to_string(ci + 1) +
                  " has optional nodes beyond its 2- or 4-way split");
        }
        const NcFace* nc = m.nc_face(h);
        for (int i = 0; i < nc->count; ++i)
          if (m.opposite(nc->slaves[i]) != h) {
            ++r.nonreciprocal;
            problem("graded face of hex " + std::to_string(ci + 1) +
                    " is not reciprocal");
          }
        continue;
      }
      const HalfFaceId o = m.opposite(h);
      if (!o.is_valid()) {
        ++r.boundary_faces;
        continue;
      }
      if (!m.is_alive(cell_of(o))) {
        ++r.nonreciprocal;
        problem("hex " + std::to_string(ci + 1) + " face " +
                std::to_string(lf) + " links to removed hex " +
                std::to_string(cell_of(o).idx() + 1));
        continue;
      }
      if (m.is_master(o)) continue;  // slave side of a graded face
      if (m.opposite(o) != h) {
        ++r.nonreciprocal;
        problem("hex " + std::to_string(ci + 1) + " face " +
                std::to_string(lf) + " adjacency is not reciprocal");
        continue;
      }
      if (sorted(m.face_corners(h)) != sorted(m.face_corners(o))) {
        ++r.nonreciprocal;
        problem("hex " + std::to_string(ci + 1) + " face " +
                std::to_string(lf) + " is linked to a face with other corners");
        continue;
      }
      if (h < o) ++r.interior_faces;
    }
  }
}

}  // namespace

void require_adjacency(const HexMesh& m, std::string_view who) {
  if (!m.has_adjacency())
    throw InvalidInput(
        std::string(who) +
        ": the mesh has no adjacency (call HexMesh::build_adjacency() first)");
}

TopologyReport check_topology(const HexMesh& m) {
  require_adjacency(m, "check_topology");
  TopologyReport r;
  r.nodes = m.num_nodes();
  const std::size_t nv = m.num_node_slots();
  const std::size_t nc = m.num_cell_slots();
  std::vector<std::uint8_t> used(nv, 0);
  // blocks in cell order, each with its own report: the first problems
  // are the same for every thread count
  std::vector<TopologyReport> part(resolve_threads(0));
  parallel_blocks(nc, 0, 32768,
                  [&](std::size_t b, std::size_t lo, std::size_t hi) {
                    check_cells(m, lo, hi, part[b]);
                  });
  for (const auto& p : part) {
    r.cells += p.cells;
    r.interior_faces += p.interior_faces;
    r.boundary_faces += p.boundary_faces;
    r.graded_faces += p.graded_faces;
    r.nonreciprocal += p.nonreciprocal;
    r.inverted += p.inverted;
    r.bad_nodes += p.bad_nodes;
    for (const auto& s : p.problems)
      if (r.problems.size() < 20) r.problems.push_back(s);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    if (!m.is_alive(CellId(c))) continue;
    for (int s = 0; s < 26; ++s) {
      const NodeId v = m.slot(CellId(c), s);
      if (v.is_valid() && v.idx() < nv) used[v.idx()] = 1;
      if (s == 7 && !m.is_transition(CellId(c))) break;
    }
  }
  const NonConformity open = find_nonconforming_faces(m);
  r.nonconforming_faces = open.faces;
  if (open.faces)
    r.problems.push_back("non-conforming (" + std::to_string(open.faces) +
                         " faces): " + open.first);
  for (std::size_t v = 0; v < nv; ++v)
    if (m.is_alive(NodeId(v)) && !used[v]) ++r.unused_nodes;
  if (r.unused_nodes)
    r.problems.push_back(std::to_string(r.unused_nodes) +
                         " nodes belong to no element");
  return r;
}

}  // namespace tthex
