// tthex -- mesh file dispatch by extension, and the conversion of a file's
// contents into a HexMesh or a TetMesh.
#include "hexmesh/io/mesh_io.h"

#include "core/file_io.h"
#include "hexmesh/io/mesh_io_detail.h"
#include "tetmesh/tet_io.h"

#include <algorithm>

namespace tthex {
namespace {

enum class Format { kVtu, kMsh, kTth, kTet };

Format format_of(const std::string& path) {
  const std::string e = extension(path);
  if (e == ".vtu") return Format::kVtu;
  if (e == ".msh") return Format::kMsh;
  if (e == ".tth") return Format::kTth;
  if (is_tet_file_extension(e)) return Format::kTet;
  throw InvalidInput(path + ": unknown mesh format '" + e +
                     "' (expected .vtu, .msh, .tth, .node/.ele, .unv, .inp, "
                     ".cdb, .ans, .mesh or .vtk)");
}

Format writable_format_of(const std::string& path) {
  const Format f = format_of(path);
  if (f == Format::kTet)
    throw InvalidInput(path + ": cannot write '" + extension(path) +
                       "' (meshes are written as .vtu, .msh or .tth)");
  return f;
}

// What each tet-file reader reads, for refusals.
std::string kinds_read(const std::string& format) {
  if (format == "inp")
    return "C3D4/C3D10 tets and C3D8 hexes (C3D20/C3D27 as their corners)";
  if (format == "k") return "*ELEMENT_SOLID hexes and tets";
  if (format == "unv") return "4- and 10-node tets (FE ids 111, 118)";
  if (format == "medit") return "Tetrahedra";
  if (format == "vtk") return "VTK_TETRA and VTK_QUADRATIC_TETRA cells";
  if (format == "cdb" || format == "ans")
    return "4- and 10-node tets, or bricks in the I,J,K,K,L,L,L,L form";
  return "4- and 10-node tets";
}

MeshContents contents_of(TetFile&& f, const std::string& path) {
  MeshContents c;
  c.points = std::move(f.points);
  c.node_ids = std::move(f.node_ids);
  c.tets = std::move(f.tets);
  c.tet_materials = std::move(f.materials);
  c.material_names = std::move(f.material_names);
  c.skipped_elements = f.skipped_elements - f.hexes.size();
  c.warnings = std::move(f.warnings);
  // a deck's hexes in element-id order (.inp groups them by material):
  // tthex export numbers them in cell order
  std::vector<std::size_t> order(f.hexes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) {
                     return f.hex_ids[a] < f.hex_ids[b];
                   });
  for (std::size_t i : order) {
    c.hexes.push_back(f.hexes[i]);
    c.hex_materials.push_back(f.hex_materials[i]);
  }
  if (c.tets.empty() && c.hexes.empty() && c.skipped_elements)
    throw InvalidInput(path + ": none of its " +
                       std::to_string(c.skipped_elements) +
                       " elements is of a kind tthex reads from " +
                       extension(path) + " (" + kinds_read(f.format) + ")");
  if (!c.hexes.empty()) {
    // a hex mesh keeps the file's ids, 1-based in solver decks
    for (auto& v : c.node_ids) v -= 1;
    io::graded_from_deck(c, f, path);
  }
  return c;
}

// Node ids for the points of c: the file's ids when present, unique and
// small enough, else file order. Returns the number of node slots.
std::size_t node_ids_of(const MeshContents& c, std::vector<std::uint32_t>& id) {
  const std::size_t n = c.points.size();
  id.resize(n);
  bool keep = c.node_ids.size() == n && n > 0;
  std::int64_t mx = -1;
  if (keep)
    for (std::int64_t v : c.node_ids) {
      if (v < 0 || v > io::max_kept_node_id(n)) {
        keep = false;
        break;
      }
      mx = std::max(mx, v);
    }
  if (keep) {
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(mx) + 1, 0);
    for (std::size_t i = 0; i < n && keep; ++i) {
      auto& s = seen[static_cast<std::size_t>(c.node_ids[i])];
      if (s) keep = false;
      s = 1;
      id[i] = static_cast<std::uint32_t>(c.node_ids[i]);
    }
    if (keep) return static_cast<std::size_t>(mx) + 1;
  }
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
  return n;
}

HexMesh to_hex_mesh(const MeshContents& c) {
  HexMesh m;
  std::vector<std::uint32_t> id;
  const std::size_t slots = node_ids_of(c, id);
  m.reserve(slots, c.hexes.size());
  for (std::size_t v = 0; v < slots; ++v) m.add_node(Point::Zero());
  std::vector<std::uint8_t> used(slots, 0);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    m.set_point(NodeId(id[i]), c.points[i]);
    used[id[i]] = 1;
  }
  for (std::size_t v = 0; v < slots; ++v)
    if (!used[v]) m.remove_node(NodeId(v));
  for (std::size_t h = 0; h < c.hexes.size(); ++h) {
    HexCorners q;
    for (int a = 0; a < 8; ++a) q[a] = NodeId(id[c.hexes[h][a]]);
    m.add_hex(q, c.hex_materials[h]);
  }
  for (const auto& [h, e] : c.extra)
    for (int s = 0; s < 18; ++s)
      if (e[s] != MeshContents::kNoPoint)
        m.set_slot(CellId(h), 8 + s, NodeId(id[e[s]]));
  m.material_names() = c.material_names;
  return m;
}

TetMesh to_tet_mesh(MeshContents&& c) {
  TetMesh m;
  m.reserve(c.points.size(), c.tets.size());
  for (const Point& p : c.points) m.add_node(p);
  for (std::size_t t = 0; t < c.tets.size(); ++t) {
    const auto& q = c.tets[t];
    m.add_tet({NodeId(q[0]), NodeId(q[1]), NodeId(q[2]), NodeId(q[3])},
              c.tet_materials[t]);
  }
  m.material_names() = std::move(c.material_names);
  return m;
}

}  // namespace

HexMesh io::hex_mesh_of(const MeshContents& c) { return to_hex_mesh(c); }

namespace {

// The checks of make_hex_mesh() and make_tet_mesh() that both share.
void check_points(const MeshContents& c, const std::string& what) {
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (!c.points[i].allFinite())
      throw InvalidInput(what + ": point " + std::to_string(i) +
                         " has a NaN or infinite coordinate");
}

template <std::size_t N>
void check_elements(const std::vector<std::array<std::uint32_t, N>>& e,
                    const std::vector<int>& materials, std::size_t points,
                    const char* kind, const char* kinds,
                    const std::string& what) {
  for (std::size_t i = 0; i < e.size(); ++i)
    for (std::size_t k = 0; k < N; ++k)
      if (e[i][k] >= points)
        throw InvalidInput(what + ": " + kind + " " + std::to_string(i) +
                           " corner " + std::to_string(k) + " names point " +
                           std::to_string(e[i][k]) + ", but there are " +
                           std::to_string(points) + " points");
  if (materials.size() != e.size())
    throw InvalidInput(what + ": " + std::to_string(materials.size()) +
                       " materials for " + std::to_string(e.size()) + " " +
                       kinds);
}

void check_node_ids(const MeshContents& c, const std::string& what) {
  if (c.node_ids.empty()) return;
  if (c.node_ids.size() != c.points.size())
    throw InvalidInput(what + ": " + std::to_string(c.node_ids.size()) +
                       " node ids for " + std::to_string(c.points.size()) +
                       " points");
  std::vector<std::int64_t> sorted = c.node_ids;
  std::sort(sorted.begin(), sorted.end());
  if (sorted.front() < 0)
    throw InvalidInput(what + ": negative node id " +
                       std::to_string(sorted.front()));
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw InvalidInput(what + ": node id " + std::to_string(*dup) +
                       " given to two points");
}

}  // namespace

HexMesh make_hex_mesh(const MeshContents& c, const std::string& what) {
  if (!c.tets.empty()) throw InvalidInput(what + ": tets given for a hex mesh");
  check_points(c, what);
  check_elements(c.hexes, c.hex_materials, c.points.size(), "hex", "hexes",
                 what);
  check_node_ids(c, what);
  std::vector<std::uint8_t> has_row(c.hexes.size(), 0);
  for (const auto& [h, e] : c.extra) {
    const std::string cell = "transition slots of hex " + std::to_string(h);
    if (h >= c.hexes.size())
      throw InvalidInput(what + ": " + cell + ", but there are " +
                         std::to_string(c.hexes.size()) + " hexes");
    if (has_row[h]) throw InvalidInput(what + ": " + cell + " given twice");
    has_row[h] = 1;
    for (int s = 0; s < 18; ++s)
      if (e[s] != MeshContents::kNoPoint && e[s] >= c.points.size())
        throw InvalidInput(what + ": " + cell + ": slot " +
                           std::to_string(s + 8) + " names point " +
                           std::to_string(e[s]) + ", but there are " +
                           std::to_string(c.points.size()) + " points");
    const std::string err = io::check_slot_row(c.hexes[h], e);
    if (!err.empty())
      throw InvalidInput(what + ": hex " + std::to_string(h) + ": " + err);
  }
  return to_hex_mesh(c);
}

TetMesh make_tet_mesh(MeshContents c, const std::string& what) {
  if (!c.hexes.empty())
    throw InvalidInput(what + ": hexes given for a tet mesh");
  check_points(c, what);
  check_elements(c.tets, c.tet_materials, c.points.size(), "tet", "tets", what);
  return to_tet_mesh(std::move(c));
}

MeshContents read_mesh_contents(const std::string& path) {
  const Format f = format_of(path);
  if (f == Format::kTet) return contents_of(read_tet_file(path), path);
  const std::string text = read_file(path);
  switch (f) {
    case Format::kVtu:
      return io::read_vtu(path, text);
    case Format::kMsh:
      return io::read_msh(path, text);
    case Format::kTth:
    case Format::kTet:
      break;
  }
  return io::read_tth(path, text);
}

TetFile read_tet_contents(const std::string& path) {
  const Format f = format_of(path);
  if (f == Format::kTet) {
    TetFile t = read_tet_file(path);
    if (t.tets.empty() && !t.hexes.empty())
      throw InvalidInput(path + ": holds hexes, a tet mesh was expected");
    if (t.tets.empty() && t.skipped_elements)
      throw InvalidInput(path + ": none of its " +
                         std::to_string(t.skipped_elements) +
                         " elements is of a kind tthex reads from " +
                         extension(path) + " (" + kinds_read(t.format) + ")");
    return t;
  }
  MeshContents c = read_mesh_contents(path);
  if (!c.hexes.empty())
    throw InvalidInput(path + ": holds hexes, a tet mesh was expected");
  if (c.tets.empty()) throw InvalidInput(path + ": holds no tets");
  TetFile t;
  t.format = f == Format::kMsh ? "msh" : f == Format::kVtu ? "vtu" : "tth";
  t.points = std::move(c.points);
  // the file's ids (docs/formats.md, "Numbering"): tags, node_id, or the
  // position counted from 1
  t.node_ids = std::move(c.node_ids);
  for (auto& v : t.node_ids) v += 1;
  if (t.node_ids.size() != t.points.size()) {
    t.node_ids.resize(t.points.size());
    for (std::size_t i = 0; i < t.points.size(); ++i)
      t.node_ids[i] = static_cast<std::int64_t>(i) + 1;
  }
  t.tets = std::move(c.tets);
  t.materials = std::move(c.tet_materials);
  t.tet_ids.resize(t.tets.size());
  for (std::size_t i = 0; i < t.tets.size(); ++i)
    t.tet_ids[i] = static_cast<std::int64_t>(i) + 1;
  t.material_names = std::move(c.material_names);
  t.skipped_elements = c.skipped_elements;
  t.warnings = std::move(c.warnings);
  return t;
}

MeshFile read_mesh(const std::string& path) {
  MeshContents c = read_mesh_contents(path);
  MeshFile r;
  r.warnings = c.warnings;
  if (!c.hexes.empty() && !c.tets.empty())
    throw InvalidInput(path + ": mixed tets and hexes not supported (" +
                       std::to_string(c.tets.size()) + " tets, " +
                       std::to_string(c.hexes.size()) + " hexes)");
  if (c.hexes.empty() && c.tets.empty() && c.skipped_elements)
    throw InvalidInput(
        path + ": none of its " + std::to_string(c.skipped_elements) +
        " elements is of a kind tthex reads from " + extension(path) + " (" +
        (extension(path) == ".vtu" ? "VTK_TETRA and VTK_HEXAHEDRON cells"
                                   : "4-node tets and 8-node hexes") +
        ")");
  if (!c.tets.empty())
    r.tets = to_tet_mesh(std::move(c));
  else
    r.hexes = to_hex_mesh(std::move(c));
  return r;
}

HexMesh read_hex_mesh(const std::string& path) {
  MeshFile f = read_mesh(path);
  if (!f.hexes)
    throw InvalidInput(path + ": holds tets, a hex mesh was expected");
  return std::move(*f.hexes);
}

TetMesh read_tet_mesh(const std::string& path) {
  MeshFile f = read_mesh(path);
  if (!f.tets) {
    if (f.hexes && f.hexes->num_cells() > 0)
      throw InvalidInput(path + ": holds hexes, a tet mesh was expected");
    throw InvalidInput(path + ": holds no tets");
  }
  return std::move(*f.tets);
}

void write_hex_mesh(const HexMesh& m, const std::string& path,
                    const WriteOptions& opt) {
  switch (writable_format_of(path)) {
    case Format::kVtu:
      return write_vtu(m, path, opt);
    case Format::kMsh:
      if (!opt.cell_fields.empty())
        throw InvalidInput(path + ": .msh cannot hold cell fields; use .vtu");
      return write_msh(m, path, opt);
    case Format::kTth:
      if (!opt.cell_fields.empty())
        throw InvalidInput(path + ": .tth cannot hold cell fields; use .vtu");
      return write_tth(m, path);
    case Format::kTet:
      break;
  }
}

void write_tet_mesh(const TetMesh& m, const std::string& path, bool vtu_ascii) {
  switch (writable_format_of(path)) {
    case Format::kVtu:
      return io::write_vtu_tets(m, path, vtu_ascii);
    case Format::kMsh:
      return io::write_msh_tets(m, path);
    case Format::kTth:
      throw InvalidInput(path + ": .tth holds hex meshes only");
    case Format::kTet:
      break;
  }
}

}  // namespace tthex
