// tthex -- the native .tth text format of 8- to 26-node hexes
// (docs/formats.md has the grammar).
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <limits>
#include <set>

namespace tthex {
namespace {

constexpr int kTthVersion = 1;

std::string one_line(const std::string& s) {
  std::string r;
  for (char c : s) r += (c == '\n' || c == '\r') ? ' ' : c;
  while (!r.empty() && (r.back() == ' ' || r.back() == '\t')) r.pop_back();
  std::size_t b = 0;
  while (b < r.size() && (r[b] == ' ' || r[b] == '\t')) ++b;
  return r.substr(b);
}

}  // namespace

void write_tth(const HexMesh& m, const std::string& path) {
  std::set<int> mats;
  for (const auto& [id, name] : m.material_names()) mats.insert(id);
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId h(c);
    if (!m.is_alive(h)) continue;
    mats.insert(m.material(h));
    for (int s = 0; s < 26; ++s) {
      const NodeId v = m.slot(h, s);
      if (!v.is_valid()) {
        if (s < 8)
          throw InvalidInput(path + ": hex " + std::to_string(c) +
                             " has no corner " + std::to_string(s));
        continue;
      }
      if (v.idx() >= m.num_node_slots() || !m.is_alive(v))
        throw InvalidInput(path + ": hex " + std::to_string(c) +
                           " uses missing or dead node " +
                           std::to_string(v.idx()));
    }
  }
  AtomicWriter w(path);
  w << "TTHEX " << kTthVersion << '\n';
  w << "MATERIALS " << mats.size() << '\n';
  for (int mat : mats) {
    w << mat;
    auto it = m.material_names().find(mat);
    if (it != m.material_names().end()) {
      const std::string n = one_line(it->second);
      if (!n.empty()) w << ' ' << n;
    }
    w << '\n';
  }
  w << "NODES " << m.num_nodes() << '\n';
  for (std::size_t v = 0; v < m.num_node_slots(); ++v) {
    if (!m.is_alive(NodeId(v))) continue;
    const Point& p = m.point(NodeId(v));
    w << v + 1 << ' ' << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  w << "HEXES " << m.num_cells() << '\n';
  std::size_t id = 0;
  for (std::size_t c = 0; c < m.num_cell_slots(); ++c) {
    const CellId h(c);
    if (!m.is_alive(h)) continue;
    w << ++id << ' ' << m.material(h);
    const HexCorners& q = m.corners(h);
    for (int s = 0; s < 8; ++s) w << ' ' << q[s].idx() + 1;
    if (!m.is_transition(h)) {
      w << " 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
      continue;
    }
    for (int s = 8; s < 26; ++s) {
      const NodeId v = m.slot(h, s);
      w << ' ' << (v.is_valid() ? v.idx() + 1 : 0u);
    }
    w << '\n';
  }
  w << "END\n";
  w.commit();
}

namespace io {

namespace {

constexpr auto kIntMin = std::numeric_limits<int>::min();
constexpr auto kIntMax = std::numeric_limits<int>::max();

// read_tth()'s sections, in file order.

void read_tth_materials(TextCursor& cur, MeshContents& out) {
  cur.expect("MATERIALS");
  const std::int64_t nm = cur.integer("number of materials");
  cur.check_count(nm, 2, "material");
  cur.rest_of_line();
  std::set<int> listed;
  for (std::int64_t i = 0; i < nm; ++i) {
    const std::size_t at = (cur.skip_space(), cur.pos());
    const int mat =
        static_cast<int>(cur.integer("material id", kIntMin, kIntMax));
    const std::string_view name = cur.rest_of_line();
    if (!listed.insert(mat).second)
      cur.fail_at(at, "material " + std::to_string(mat) + " listed twice");
    if (!name.empty()) out.material_names[mat] = std::string(name);
  }
}

// The nodes; returns node id -> point index (kNoPoint for an id not
// listed), indexed up to the last id.
std::vector<std::uint32_t> read_tth_nodes(TextCursor& cur, MeshContents& out) {
  cur.expect("NODES");
  const std::int64_t nn = cur.integer("number of nodes");
  cur.check_count(nn, 8, "node");
  const std::int64_t max_id =
      max_kept_node_id(static_cast<std::size_t>(nn)) + 1;
  out.points.reserve(static_cast<std::size_t>(nn));
  out.node_ids.reserve(static_cast<std::size_t>(nn));
  std::int64_t last = 0;
  for (std::int64_t i = 0; i < nn; ++i) {
    const std::size_t at = (cur.skip_space(), cur.pos());
    const std::int64_t id = cur.integer("node id");
    if (id < 1 || id > max_id)
      cur.fail_at(at, "node id " + std::to_string(id) + " out of range [1, " +
                          std::to_string(max_id) + "]");
    if (id <= last)
      cur.fail_at(at, id == last
                          ? "duplicate node id " + std::to_string(id)
                          : "node ids must increase (" + std::to_string(id) +
                                " after " + std::to_string(last) + ")");
    last = id;
    Point p;
    p[0] = cur.real("x coordinate");
    p[1] = cur.real("y coordinate");
    p[2] = cur.real("z coordinate");
    out.points.push_back(p);
    out.node_ids.push_back(id - 1);
  }
  // node id -> point index
  std::vector<std::uint32_t> index(static_cast<std::size_t>(last) + 1,
                                   MeshContents::kNoPoint);
  for (std::size_t i = 0; i < out.node_ids.size(); ++i)
    index[static_cast<std::size_t>(out.node_ids[i] + 1)] =
        static_cast<std::uint32_t>(i);
  return index;
}

void read_tth_hexes(TextCursor& cur, std::string_view text,
                    const std::vector<std::uint32_t>& index,
                    MeshContents& out) {
  const std::int64_t last = static_cast<std::int64_t>(index.size()) - 1;
  cur.expect("HEXES");
  const std::int64_t nh = cur.integer("number of hexes");
  cur.check_count(nh, 56, "hex");
  out.hexes.reserve(static_cast<std::size_t>(nh));
  out.hex_materials.reserve(static_cast<std::size_t>(nh));
  for (std::int64_t i = 0; i < nh; ++i) {
    const std::size_t at = (cur.skip_space(), cur.pos());
    const std::int64_t id = cur.integer("hex id");
    if (id != i + 1)
      cur.fail_at(at, "hex id " + std::to_string(id) + " where " +
                          std::to_string(i + 1) +
                          " was expected (ids are 1..n)");
    out.hex_materials.push_back(
        static_cast<int>(cur.integer("material id", kIntMin, kIntMax)));
    std::array<std::uint32_t, 26> s;
    bool extra = false;
    for (int k = 0; k < 26; ++k) {
      const std::size_t nat = (cur.skip_space(), cur.pos());
      const std::int64_t v = cur.integer("node id");
      if (v == 0) {
        if (k < 8)
          cur.fail_at(nat, "hex " + std::to_string(id) + ": corner slot " +
                               std::to_string(k) + " is empty");
        s[k] = MeshContents::kNoPoint;
        continue;
      }
      if (v < 0 || v > last ||
          index[static_cast<std::size_t>(v)] == MeshContents::kNoPoint)
        cur.fail_at(nat, "hex " + std::to_string(id) + " names missing node " +
                             std::to_string(v));
      s[k] = index[static_cast<std::size_t>(v)];
      extra = extra || k >= 8;
    }
    cur.skip_blank();
    if (cur.pos() < text.size() && text[cur.pos()] != '\n')
      cur.fail("hex " + std::to_string(id) + " has more than 26 node slots");
    auto& q = out.hexes.emplace_back();
    std::copy(s.begin(), s.begin() + 8, q.begin());
    if (extra) {
      auto& e = out.extra.emplace_back();
      e.first = static_cast<std::uint32_t>(i);
      std::copy(s.begin() + 8, s.end(), e.second.begin());
    }
  }
}

}  // namespace

MeshContents read_tth(const std::string& path, std::string_view text) {
  TextCursor cur(text, path);
  MeshContents out;
  const std::size_t head = (cur.skip_space(), cur.pos());
  if (cur.peek() != "TTHEX")
    cur.fail_at(head, "not a .tth file (no 'TTHEX' header)");
  cur.expect("TTHEX");
  const std::size_t vat = cur.pos();
  const std::int64_t ver = cur.integer("version");
  if (ver != kTthVersion)
    cur.fail_at(vat, "unsupported .tth version " + std::to_string(ver));
  read_tth_materials(cur, out);
  const std::vector<std::uint32_t> index = read_tth_nodes(cur, out);
  read_tth_hexes(cur, text, index, out);
  cur.expect("END");
  if (!cur.at_end()) cur.fail("text after END");
  return out;
}

}  // namespace io
}  // namespace tthex
