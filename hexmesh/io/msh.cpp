// tthex -- Gmsh .msh: writes 4.1 ASCII, reads 4.1 and 2.2, ASCII and binary
// (either byte order, as the leading binary 1 tells).
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace tthex {
namespace {

using io::TextCursor;

constexpr int kMshTet = 4;
constexpr int kMshHex = 5;
constexpr int kMshLine3 = 8;
constexpr int kMshQuad9 = 10;

// Material 0 is written as this physical tag: gmsh does not keep physical
// tag 0 when it saves a file (its $PhysicalNames entry comes back as tag 1
// while the entity keeps 0; gmsh 4.8.4), and in MSH 2.2 a physical tag 0
// means "none". Read back as 0 (docs/formats.md).
constexpr int kMaterial0Tag = std::numeric_limits<int>::max();
int physical_tag(int material) {
  return material == 0 ? kMaterial0Tag : material;
}
int material_of(int tag) { return tag == kMaterial0Tag ? 0 : tag; }

// ---- writing --------------------------------------------------------------

// The writer's view of the two mesh kinds, with gmsh's element types.
struct HexAccess : io::MeshAccess<HexMesh> {
  static constexpr int kType = kMshHex;
};
struct TetAccess : io::MeshAccess<TetMesh> {
  static constexpr int kType = kMshTet;
};

std::string quoted_name(const std::string& s) {
  std::string r;
  for (char c : s)
    if (c != '"' && c != '\n' && c != '\r') r += c;
  return r;
}

// Bounding box of the nodes of the graded lines or quads.
template <class Elems>
std::pair<Point, Point> box_of(const Elems& elems,
                               const std::vector<Point>& pts) {
  Point lo = Point::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& e : elems)
    for (NodeId v : e) {
      lo = lo.cwiseMin(pts[v.idx()]);
      hi = hi.cwiseMax(pts[v.idx()]);
    }
  return {lo, hi};
}

// A curve or surface entity (tag 1, physical group 1) holding the graded
// lines or quads.
template <class Elems>
void write_graded_entity(AtomicWriter& w, const Elems& elems,
                         const std::vector<Point>& pts) {
  if (elems.empty()) return;
  const auto [lo, hi] = box_of(elems, pts);
  w << 1;
  for (int k = 0; k < 3; ++k) w << ' ' << lo[k];
  for (int k = 0; k < 3; ++k) w << ' ' << hi[k];
  w << " 1 1 0\n";
}

template <class Elems>
void write_graded_block(AtomicWriter& w, const Elems& elems, int dim, int type,
                        std::size_t& tag) {
  if (elems.empty()) return;
  w << dim << " 1 " << type << ' ' << elems.size() << '\n';
  for (const auto& e : elems) {
    w << ++tag;
    for (NodeId v : e) w << ' ' << v.idx() + 1;
    w << '\n';
  }
}

// What the writer's sections need: the materials with their bounding boxes
// and entity numbers, the live nodes' count and tag range, the cells and
// the runs of equal material (element blocks).
struct MshLayout {
  struct Box {
    Point lo = Point::Constant(std::numeric_limits<double>::infinity());
    Point hi = -lo;
    int entity = 0;
  };
  std::map<int, Box> mats;
  std::size_t nodes = 0, cells = 0, blocks = 0;
  std::size_t min_tag = 0, max_tag = 0;
};

template <class Mesh>
MshLayout msh_layout(const Mesh& a, const std::vector<Point>& pts,
                     const std::string& path) {
  MshLayout l;
  for (std::size_t v = 0; v < a.node_slots(); ++v)
    if (a.node_alive(v)) {
      if (!l.nodes) l.min_tag = v + 1;
      l.max_tag = v + 1;
      ++l.nodes;
    }
  int prev = 0;
  for (std::size_t c = 0; c < a.cell_slots(); ++c) {
    if (!a.cell_alive(c)) continue;
    const int mat = a.material(c);
    if (mat == kMaterial0Tag)
      throw InvalidInput(path + ": material " + std::to_string(mat) +
                         " cannot be written to .msh (its physical tag stands "
                         "for material 0)");
    if (mat < 0)
      throw InvalidInput(path + ": material " + std::to_string(mat) +
                         " cannot be a gmsh physical tag (must be >= 0)");
    if (!l.cells || mat != prev) ++l.blocks;
    prev = mat;
    ++l.cells;
    MshLayout::Box& b = l.mats[mat];
    for (NodeId v : a.corners(c)) {
      if (!v.is_valid() || v.idx() >= a.node_slots() || !a.node_alive(v.idx()))
        throw InvalidInput(path + ": element " + std::to_string(c) +
                           " uses a missing or dead node");
      b.lo = b.lo.cwiseMin(pts[v.idx()]);
      b.hi = b.hi.cwiseMax(pts[v.idx()]);
    }
  }
  int next_entity = 1;
  for (auto& [mat, b] : l.mats) b.entity = next_entity++;
  return l;
}

// $MeshFormat, $PhysicalNames (one per material) and $Entities (a volume
// per material).
void write_msh_entities(AtomicWriter& w, const MshLayout& l,
                        const std::map<int, std::string>& names,
                        const std::vector<Point>& pts,
                        const io::GradedElements& g) {
  w << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::size_t nl = g.lines.size(), nq = g.quads.size();
  w << "$PhysicalNames\n"
    << l.mats.size() + (nl ? 1 : 0) + (nq ? 1 : 0) << '\n';
  if (nl) w << "1 1 \"" << io::kMshMidedgeGroup << "\"\n";
  if (nq) w << "2 1 \"" << io::kMshMidfaceGroup << "\"\n";
  for (const auto& [mat, b] : l.mats) {
    auto it = names.find(mat);
    w << "3 " << physical_tag(mat) << " \"";
    if (it != names.end() && !it->second.empty())
      w << quoted_name(it->second);
    else
      w << "material_" << mat;
    w << "\"\n";
  }
  w << "$EndPhysicalNames\n";
  w << "$Entities\n0 " << (nl ? 1 : 0) << ' ' << (nq ? 1 : 0) << ' '
    << l.mats.size() << '\n';
  write_graded_entity(w, g.lines, pts);
  write_graded_entity(w, g.quads, pts);
  for (const auto& [mat, b] : l.mats) {
    w << b.entity;
    for (int k = 0; k < 3; ++k) w << ' ' << b.lo[k];
    for (int k = 0; k < 3; ++k) w << ' ' << b.hi[k];
    w << " 1 " << physical_tag(mat) << " 0\n";
  }
  w << "$EndEntities\n";
}

// all nodes in one block of the first volume entity
template <class Mesh>
void write_msh_nodes(AtomicWriter& w, const Mesh& a,
                     const std::vector<Point>& pts, const MshLayout& l) {
  w << "$Nodes\n"
    << (l.nodes ? 1 : 0) << ' ' << l.nodes << ' ' << l.min_tag << ' '
    << l.max_tag << '\n';
  if (l.nodes) {
    w << "3 1 0 " << l.nodes << '\n';
    for (std::size_t v = 0; v < a.node_slots(); ++v)
      if (a.node_alive(v)) w << v + 1 << '\n';
    for (std::size_t v = 0; v < a.node_slots(); ++v)
      if (a.node_alive(v)) {
        const Point& p = pts[v];
        w << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
      }
  }
  w << "$EndNodes\n";
}

// one element block per run of equal material, in its material's entity,
// then the graded lines and quads
template <class Mesh>
void write_msh_elements(AtomicWriter& w, const Mesh& a, const MshLayout& l,
                        const io::GradedElements& g) {
  const std::size_t nl = g.lines.size(), nq = g.quads.size();
  const std::size_t all = l.cells + nl + nq;
  w << "$Elements\n"
    << l.blocks + (nl ? 1 : 0) + (nq ? 1 : 0) << ' ' << all << ' '
    << (all ? 1 : 0) << ' ' << all << '\n';
  std::size_t tag = 0, c = 0;
  while (c < a.cell_slots()) {
    if (!a.cell_alive(c)) {
      ++c;
      continue;
    }
    const int mat = a.material(c);
    std::size_t e = c, n = 0;
    for (; e < a.cell_slots(); ++e) {
      if (!a.cell_alive(e)) continue;
      if (a.material(e) != mat) break;
      ++n;
    }
    w << "3 " << l.mats.at(mat).entity << ' ' << Mesh::kType << ' ' << n
      << '\n';
    for (; c < e; ++c) {
      if (!a.cell_alive(c)) continue;
      w << ++tag;
      for (NodeId v : a.corners(c)) w << ' ' << v.idx() + 1;
      w << '\n';
    }
  }
  write_graded_block(w, g.lines, 1, kMshLine3, tag);
  write_graded_block(w, g.quads, 2, kMshQuad9, tag);
  w << "$EndElements\n";
}

template <class Mesh>
void write_msh_impl(const Mesh& a, const std::vector<Point>& pts,
                    const std::map<int, std::string>& names,
                    const std::string& path, const io::GradedElements& g = {}) {
  const MshLayout l = msh_layout(a, pts, path);
  AtomicWriter w(path);
  write_msh_entities(w, l, names, pts, g);
  write_msh_nodes(w, a, pts, l);
  write_msh_elements(w, a, l, g);
  w.commit();
}

// ---- reading --------------------------------------------------------------

class MshReader {
 public:
  MshReader(const std::string& path, std::string_view text)
      : cur_(text, path) {}

  MeshContents read() {
    cur_.expect("$MeshFormat");
    const std::size_t at = cur_.pos();
    const std::string_view ver = cur_.token("version");
    const std::int64_t type = cur_.integer("file type", 0, 1);
    const std::int64_t dsize = cur_.integer("data size");
    if (ver == "4.1")
      v4_ = true;
    else if (ver == "2.2" || ver == "2.1" || ver == "2")
      v4_ = false;
    else
      cur_.fail_at(at, "unsupported .msh version '" + std::string(ver) +
                           "' (4.1 and 2.2 are read)");
    if (type == 1) {
      binary_ = true;
      if (dsize != 8)
        cur_.fail_at(at, "binary .msh with data size " + std::to_string(dsize) +
                             " (8 is read)");
      cur_.skip_line();
      const std::uint32_t one = raw<std::uint32_t>("the binary 1");
      if (one != 1) {
        swap_ = true;
        if (swap_bytes(one) != 1)
          cur_.fail("binary .msh: bad endianness marker");
      }
    }
    cur_.expect("$EndMeshFormat");
    while (!cur_.at_end()) {
      const std::size_t sec = cur_.pos();
      const std::string_view name = cur_.token("section");
      if (name.empty() || name[0] != '$')
        cur_.fail_at(sec, "expected a $Section, found '" +
                              std::string(name.substr(0, 40)) + "'");
      const std::string n(name.substr(1));
      if (n == "PhysicalNames")
        physical_names();
      else if (n == "Entities" && v4_)
        binary_ ? entities_bin() : entities();
      else if (n == "Nodes")
        binary_ ? (v4_ ? nodes4_bin() : nodes2_bin())
                : (v4_ ? nodes4() : nodes2());
      else if (n == "Elements")
        binary_ ? (v4_ ? elements4_bin() : elements2_bin())
                : (v4_ ? elements4() : elements2());
      else {
        skip_section(n, sec);
        continue;
      }
      cur_.expect("$End" + n);
    }
    if (!have_nodes_) cur_.fail("no $Nodes section");
    io::slots_from_graded(out_, lines_, quads_,
                          [this](std::size_t pos, const std::string& what) {
                            cur_.fail_at(pos, what);
                          });
    return std::move(out_);
  }

 private:
  void skip_section(const std::string& n, std::size_t sec) {
    const std::string end = "$End" + n;
    const std::size_t e = cur_.text().find(end, cur_.pos());
    if (e == std::string_view::npos)
      cur_.fail_at(sec, "section $" + n + " has no " + end);
    cur_.set_pos(e + end.size());
  }

  void physical_names() {
    const std::int64_t n = cur_.integer("number of physical names");
    cur_.check_count(n, 6, "physical name");
    for (std::int64_t i = 0; i < n; ++i) {
      const int dim = static_cast<int>(cur_.integer("dimension", 0, 3));
      const int tag = static_cast<int>(
          cur_.integer("physical tag", std::numeric_limits<int>::min(),
                       std::numeric_limits<int>::max()));
      std::string_view s = cur_.rest_of_line();
      if (s.size() < 2 || s.front() != '"' || s.back() != '"')
        cur_.fail_at(cur_.pos() - 1, "physical name must be quoted");
      const std::string_view name = s.substr(1, s.size() - 2);
      // "material_<id>" is the name the writer gives an unnamed material
      if (dim == 3 && name != "material_" + std::to_string(material_of(tag)))
        out_.material_names[material_of(tag)] = std::string(name);
      if ((dim == 1 && name == io::kMshMidedgeGroup) ||
          (dim == 2 && name == io::kMshMidfaceGroup))
        graded_phys_[dim - 1] = tag;
    }
  }

  void entities() {
    std::int64_t num[4];
    for (auto& k : num) {
      k = cur_.integer("number of entities");
      cur_.check_count(k, 8, "entity");
    }
    for (int dim = 0; dim < 4; ++dim)
      for (std::int64_t i = 0; i < num[dim]; ++i) {
        const std::int64_t tag = cur_.integer("entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) cur_.real("coordinate");
        const std::int64_t np = cur_.integer("number of physical tags");
        cur_.check_count(np, 2, "physical tag");
        for (std::int64_t p = 0; p < np; ++p) {
          const std::int64_t ph = cur_.integer("physical tag");
          if (p == 0 && dim == 3)
            volume_phys_[tag] = material_of(clamp_int(ph));
          if (dim == 1 || dim == 2) graded_entity(dim, tag, ph);
        }
        if (dim > 0) {
          const std::int64_t nb = cur_.integer("number of bounding entities");
          cur_.check_count(nb, 2, "bounding entity");
          for (std::int64_t b = 0; b < nb; ++b) cur_.integer("bounding entity");
        }
      }
  }

  int clamp_int(std::int64_t v) {
    if (v < std::numeric_limits<int>::min() ||
        v > std::numeric_limits<int>::max())
      cur_.fail("tag " + std::to_string(v) + " out of range");
    return static_cast<int>(v);
  }

  void begin_nodes(std::int64_t n) {
    if (have_nodes_) cur_.fail("second $Nodes section");
    cur_.check_count(n, 8, "node");
    out_.points.reserve(static_cast<std::size_t>(n));
    out_.node_ids.reserve(static_cast<std::size_t>(n));
  }

  std::int64_t node_tag() {
    return cur_.integer("node tag", 1,
                        std::numeric_limits<std::int64_t>::max());
  }

  Point point() {
    Point p;
    p[0] = cur_.real("x coordinate");
    p[1] = cur_.real("y coordinate");
    p[2] = cur_.real("z coordinate");
    return p;
  }

  void end_nodes(std::size_t at) {
    tags_.build(out_.node_ids, cur_, at);
    for (auto& t : out_.node_ids) t -= 1;  // our ids are tag - 1
    have_nodes_ = true;
  }

  void nodes4() {
    const std::size_t at = cur_.pos();
    const std::int64_t blocks = cur_.integer("number of node blocks");
    const std::int64_t n = cur_.integer("number of nodes");
    cur_.integer("min node tag");
    cur_.integer("max node tag");
    cur_.check_count(blocks, 8, "node block");
    begin_nodes(n);
    for (std::int64_t b = 0; b < blocks; ++b) {
      const std::int64_t dim = cur_.integer("entity dimension", 0, 3);
      cur_.integer("entity tag");
      const std::int64_t param = cur_.integer("parametric flag", 0, 1);
      const std::size_t bat = cur_.pos();
      const std::int64_t k = cur_.integer("nodes in block");
      if (k < 0 || static_cast<std::uint64_t>(k) >
                       static_cast<std::uint64_t>(n) - out_.points.size())
        cur_.fail_at(bat, "node blocks hold more than the " +
                              std::to_string(n) + " nodes announced");
      const std::size_t first = out_.node_ids.size();
      for (std::int64_t i = 0; i < k; ++i) out_.node_ids.push_back(node_tag());
      for (std::int64_t i = 0; i < k; ++i) {
        out_.points.push_back(point());
        if (param)
          for (std::int64_t d = 0; d < dim; ++d)
            cur_.real("parametric coordinate");
      }
      (void)first;
    }
    if (out_.points.size() != static_cast<std::size_t>(n))
      cur_.fail("node blocks hold " + std::to_string(out_.points.size()) +
                " nodes, the header announced " + std::to_string(n));
    end_nodes(at);
  }

  void nodes2() {
    const std::size_t at = cur_.pos();
    const std::int64_t n = cur_.integer("number of nodes");
    begin_nodes(n);
    for (std::int64_t i = 0; i < n; ++i) {
      out_.node_ids.push_back(node_tag());
      out_.points.push_back(point());
    }
    end_nodes(at);
  }

  std::uint32_t node_ref(std::int64_t elem) {
    const std::size_t at = (cur_.skip_space(), cur_.pos());
    const std::int64_t t = cur_.integer("node tag");
    const std::uint32_t p = tags_.find(t);
    if (p == MeshContents::kNoPoint)
      cur_.fail_at(at, "element " + std::to_string(elem) +
                           " names missing node " + std::to_string(t));
    return p;
  }

  void end_of_element_line(std::int64_t elem, int k) {
    cur_.skip_blank();
    const auto& t = cur_.text();
    if (cur_.pos() < t.size() && t[cur_.pos()] != '\n')
      cur_.fail("element " + std::to_string(elem) + " has more than " +
                std::to_string(k) + " nodes");
  }

  template <std::size_t K>
  void element_nodes(std::int64_t elem, std::array<std::uint32_t, K>& q) {
    for (std::size_t a = 0; a < K; ++a) q[a] = node_ref(elem);
    end_of_element_line(elem, static_cast<int>(K));
  }

  void add_element(int type, std::int64_t elem, int mat) {
    if (type == kMshHex) {
      element_nodes(elem, out_.hexes.emplace_back());
      out_.hex_materials.push_back(mat);
    } else {
      element_nodes(elem, out_.tets.emplace_back());
      out_.tet_materials.push_back(mat);
    }
  }

  void elements4() {
    if (!have_nodes_) cur_.fail("$Elements before $Nodes");
    const std::int64_t blocks = cur_.integer("number of element blocks");
    const std::int64_t n = cur_.integer("number of elements");
    cur_.integer("min element tag");
    cur_.integer("max element tag");
    cur_.check_count(blocks, 8, "element block");
    cur_.check_count(n, 4, "element");
    std::int64_t total = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      const int edim = static_cast<int>(cur_.integer("entity dimension", 0, 3));
      const int entity = clamp_int(cur_.integer("entity tag"));
      const int type = clamp_int(cur_.integer("element type"));
      const std::size_t bat = cur_.pos();
      const std::int64_t k = cur_.integer("elements in block");
      if (k < 0 || k > n - total)
        cur_.fail_at(bat, "element blocks hold more than the " +
                              std::to_string(n) + " elements announced");
      total += k;
      cur_.rest_of_line();
      if (is_graded(type, edim, entity_graded(edim, entity))) {
        for (std::int64_t i = 0; i < k; ++i) {
          const std::size_t at = (cur_.skip_space(), cur_.pos());
          const std::int64_t e = cur_.integer("element tag");
          graded_element(type, at, [&] { return node_ref(e); });
          end_of_element_line(e, type == kMshLine3 ? 3 : 9);
        }
        continue;
      }
      if (type != kMshHex && type != kMshTet) {
        for (std::int64_t i = 0; i < k; ++i) {
          if (cur_.pos() >= cur_.text().size())
            cur_.fail("unexpected end of file in an element block");
          cur_.skip_line();
        }
        out_.skipped_elements += static_cast<std::size_t>(k);
        continue;
      }
      auto it = volume_phys_.find(entity);
      const int mat = it != volume_phys_.end() ? it->second : entity;
      reserve(type, k);
      for (std::int64_t i = 0; i < k; ++i)
        add_element(type, cur_.integer("element tag"), mat);
    }
    if (total != n)
      cur_.fail("element blocks hold " + std::to_string(total) +
                " elements, the header announced " + std::to_string(n));
  }

  void reserve(int type, std::int64_t k) {
    const auto u = static_cast<std::size_t>(k);
    if (type == kMshHex) {
      out_.hexes.reserve(out_.hexes.size() + u);
      out_.hex_materials.reserve(out_.hexes.size() + u);
    } else {
      out_.tets.reserve(out_.tets.size() + u);
      out_.tet_materials.reserve(out_.tets.size() + u);
    }
  }

  void elements2() {
    if (!have_nodes_) cur_.fail("$Elements before $Nodes");
    const std::int64_t n = cur_.integer("number of elements");
    cur_.check_count(n, 6, "element");
    for (std::int64_t i = 0; i < n; ++i) {
      const std::size_t at = (cur_.skip_space(), cur_.pos());
      const std::int64_t elem = cur_.integer("element tag");
      const int type = clamp_int(cur_.integer("element type"));
      if (type == kMshLine3 || type == kMshQuad9) {
        const std::int64_t nt = cur_.integer("number of tags", 0, 64);
        int phys = 0;
        for (std::int64_t t = 0; t < nt; ++t) {
          const int v = clamp_int(cur_.integer("tag"));
          if (t == 0) phys = v;
        }
        const int dim = type == kMshLine3 ? 1 : 2;
        if (is_graded(type, dim, phys == graded_phys_[dim - 1])) {
          graded_element(type, at, [&] { return node_ref(elem); });
          end_of_element_line(elem, type == kMshLine3 ? 3 : 9);
          continue;
        }
      }
      if (type != kMshHex && type != kMshTet) {
        cur_.rest_of_line();
        ++out_.skipped_elements;
        continue;
      }
      const std::int64_t nt = cur_.integer("number of tags", 0, 64);
      int phys = 0, elementary = 0;
      for (std::int64_t t = 0; t < nt; ++t) {
        const int v = clamp_int(cur_.integer("tag"));
        if (t == 0) phys = v;
        if (t == 1) elementary = v;
      }
      add_element(type, elem, phys != 0 ? material_of(phys) : elementary);
    }
  }

  // ---- binary ------------------------------------------------------------

  static std::uint32_t swap_bytes(std::uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) |
           (v << 24);
  }
  template <class T>
  T raw(const char* what) {
    const std::string_view t = cur_.text();
    if (cur_.pos() + sizeof(T) > t.size())
      cur_.fail(
          std::string("unexpected end of file in binary data, expected ") +
          what);
    T v;
    std::memcpy(&v, t.data() + cur_.pos(), sizeof v);
    if (swap_) {
      auto* b = reinterpret_cast<unsigned char*>(&v);
      std::reverse(b, b + sizeof v);
    }
    cur_.set_pos(cur_.pos() + sizeof v);
    return v;
  }
  // binary section data start after the header line's newline
  void to_binary() {
    const std::string_view t = cur_.text();
    std::size_t p = cur_.pos();
    while (p < t.size() && (t[p] == ' ' || t[p] == '\r')) ++p;
    if (p < t.size() && t[p] == '\n') ++p;
    cur_.set_pos(p);
  }
  std::int64_t size_field(const char* what) {
    const std::uint64_t v = raw<std::uint64_t>(what);
    if (v >
        static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      cur_.fail(std::string(what) + " out of range");
    return static_cast<std::int64_t>(v);
  }
  int int_field(const char* what) { return raw<std::int32_t>(what); }
  double real_field(const char* what) {
    const double v = raw<double>(what);
    if (!std::isfinite(v)) cur_.fail(std::string(what) + " is not finite");
    return v;
  }
  // nodes per element of the gmsh element types (0 = unknown)
  static int nodes_of_type(int type) {
    static const int n[] = {0,  2,  3,  4,  4, 8, 6,  5,  3,  6, 9,
                            10, 27, 18, 14, 1, 8, 20, 15, 13, 9, 10,
                            12, 15, 15, 21, 4, 5, 6,  20, 35, 56};
    if (type >= 0 && type < static_cast<int>(sizeof n / sizeof n[0]))
      return n[type];
    if (type == 92) return 64;
    if (type == 93) return 125;
    return 0;
  }

  void entities_bin() {
    to_binary();
    std::int64_t num[4];
    for (auto& k : num) {
      k = size_field("number of entities");
      cur_.check_count(k, 8, "entity");
    }
    for (int dim = 0; dim < 4; ++dim)
      for (std::int64_t i = 0; i < num[dim]; ++i) {
        const int tag = int_field("entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) real_field("coordinate");
        const std::int64_t np = size_field("number of physical tags");
        cur_.check_count(np, 4, "physical tag");
        for (std::int64_t p = 0; p < np; ++p) {
          const int ph = int_field("physical tag");
          if (p == 0 && dim == 3) volume_phys_[tag] = material_of(ph);
          if (dim == 1 || dim == 2) graded_entity(dim, tag, ph);
        }
        if (dim > 0) {
          const std::int64_t nb = size_field("number of bounding entities");
          cur_.check_count(nb, 4, "bounding entity");
          for (std::int64_t b = 0; b < nb; ++b) int_field("bounding entity");
        }
      }
  }

  void nodes4_bin() {
    to_binary();
    const std::size_t at = cur_.pos();
    const std::int64_t blocks = size_field("number of node blocks");
    const std::int64_t n = size_field("number of nodes");
    size_field("min node tag");
    size_field("max node tag");
    cur_.check_count(blocks, 20, "node block");
    begin_nodes(n);
    for (std::int64_t b = 0; b < blocks; ++b) {
      const int dim = int_field("entity dimension");
      int_field("entity tag");
      const int param = int_field("parametric flag");
      const std::int64_t k = size_field("nodes in block");
      if (dim < 0 || dim > 3 || param < 0 || param > 1)
        cur_.fail("bad node block header");
      if (static_cast<std::uint64_t>(k) >
          static_cast<std::uint64_t>(n) - out_.points.size())
        cur_.fail("node blocks hold more than the " + std::to_string(n) +
                  " nodes announced");
      for (std::int64_t i = 0; i < k; ++i) {
        const std::int64_t t = size_field("node tag");
        if (t < 1) cur_.fail("node tag " + std::to_string(t) + " out of range");
        out_.node_ids.push_back(t);
      }
      for (std::int64_t i = 0; i < k; ++i) {
        Point p;
        for (int c = 0; c < 3; ++c) p[c] = real_field("coordinate");
        out_.points.push_back(p);
        if (param)
          for (int d = 0; d < dim; ++d) real_field("parametric coordinate");
      }
    }
    if (out_.points.size() != static_cast<std::size_t>(n))
      cur_.fail("node blocks hold " + std::to_string(out_.points.size()) +
                " nodes, the header announced " + std::to_string(n));
    end_nodes(at);
  }

  std::uint32_t node_ref_bin(std::int64_t elem, std::int64_t t) {
    const std::uint32_t p = tags_.find(t);
    if (p == MeshContents::kNoPoint)
      cur_.fail("element " + std::to_string(elem) + " names missing node " +
                std::to_string(t));
    return p;
  }

  void elements4_bin() {
    if (!have_nodes_) cur_.fail("$Elements before $Nodes");
    to_binary();
    const std::int64_t blocks = size_field("number of element blocks");
    const std::int64_t n = size_field("number of elements");
    size_field("min element tag");
    size_field("max element tag");
    cur_.check_count(blocks, 20, "element block");
    cur_.check_count(n, 16, "element");
    std::int64_t total = 0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      const int edim = int_field("entity dimension");
      const int entity = int_field("entity tag");
      const int type = int_field("element type");
      const std::int64_t k = size_field("elements in block");
      if (k > n - total)
        cur_.fail("element blocks hold more than the " + std::to_string(n) +
                  " elements announced");
      total += k;
      const int nn = nodes_of_type(type);
      if (nn == 0) cur_.fail("unknown element type " + std::to_string(type));
      cur_.check_count(k, static_cast<std::size_t>(8 * (nn + 1)), "element");
      if (is_graded(type, edim, entity_graded(edim, entity))) {
        for (std::int64_t i = 0; i < k; ++i) {
          const std::size_t at = cur_.pos();
          const std::int64_t e = size_field("element tag");
          graded_element(type, at, [&] {
            return node_ref_bin(e, size_field("node tag"));
          });
        }
        continue;
      }
      if (type != kMshHex && type != kMshTet) {
        cur_.set_pos(cur_.pos() + static_cast<std::size_t>(k) *
                                      static_cast<std::size_t>(8 * (nn + 1)));
        if (cur_.pos() > cur_.text().size())
          cur_.fail("unexpected end of file in an element block");
        out_.skipped_elements += static_cast<std::size_t>(k);
        continue;
      }
      auto it = volume_phys_.find(entity);
      const int mat = it != volume_phys_.end() ? it->second : entity;
      reserve(type, k);
      for (std::int64_t i = 0; i < k; ++i) {
        const std::int64_t e = size_field("element tag");
        if (type == kMshHex) {
          auto& q = out_.hexes.emplace_back();
          for (auto& v : q) v = node_ref_bin(e, size_field("node tag"));
          out_.hex_materials.push_back(mat);
        } else {
          auto& q = out_.tets.emplace_back();
          for (auto& v : q) v = node_ref_bin(e, size_field("node tag"));
          out_.tet_materials.push_back(mat);
        }
      }
    }
    if (total != n)
      cur_.fail("element blocks hold " + std::to_string(total) +
                " elements, the header announced " + std::to_string(n));
  }

  void nodes2_bin() {
    const std::size_t at = cur_.pos();
    const std::int64_t n = cur_.integer("number of nodes");
    to_binary();
    begin_nodes(n);
    for (std::int64_t i = 0; i < n; ++i) {
      const int t = int_field("node tag");
      if (t < 1) cur_.fail("node tag " + std::to_string(t) + " out of range");
      out_.node_ids.push_back(t);
      Point p;
      for (int c = 0; c < 3; ++c) p[c] = real_field("coordinate");
      out_.points.push_back(p);
    }
    end_nodes(at);
  }

  void elements2_bin() {
    if (!have_nodes_) cur_.fail("$Elements before $Nodes");
    const std::int64_t n = cur_.integer("number of elements");
    cur_.check_count(n, 12, "element");
    to_binary();
    std::int64_t got = 0;
    while (got < n) {
      const int type = int_field("element type");
      const int k = int_field("elements following");
      const int nt = int_field("number of tags");
      const int nn = nodes_of_type(type);
      if (nn == 0) cur_.fail("unknown element type " + std::to_string(type));
      if (k < 0 || k > n - got || nt < 0 || nt > 64)
        cur_.fail("bad element block header");
      got += k;
      for (int i = 0; i < k; ++i) {
        const int e = int_field("element tag");
        int phys = 0, elementary = 0;
        for (int t = 0; t < nt; ++t) {
          const int v = int_field("tag");
          if (t == 0) phys = v;
          if (t == 1) elementary = v;
        }
        const int mat = phys != 0 ? material_of(phys) : elementary;
        const int gdim = type == kMshLine3 ? 1 : 2;
        if ((type == kMshLine3 || type == kMshQuad9) &&
            is_graded(type, gdim, phys == graded_phys_[gdim - 1])) {
          graded_element(type, cur_.pos(), [&] {
            return node_ref_bin(e, int_field("node tag"));
          });
        } else if (type == kMshHex) {
          auto& q = out_.hexes.emplace_back();
          for (auto& v : q) v = node_ref_bin(e, int_field("node tag"));
          out_.hex_materials.push_back(mat);
        } else if (type == kMshTet) {
          auto& q = out_.tets.emplace_back();
          for (auto& v : q) v = node_ref_bin(e, int_field("node tag"));
          out_.tet_materials.push_back(mat);
        } else {
          for (int v = 0; v < nn; ++v) int_field("node tag");
          ++out_.skipped_elements;
        }
      }
    }
  }

  // ---- the transition elements' lines and quads ---------------------------

  // Entities of dimension 1 and 2 in our physical groups.
  void graded_entity(int dim, std::int64_t tag, std::int64_t phys) {
    if (phys == graded_phys_[dim - 1]) graded_entities_[dim - 1].push_back(tag);
  }
  bool entity_graded(int dim, std::int64_t tag) const {
    if (dim != 1 && dim != 2) return false;
    const auto& e = graded_entities_[dim - 1];
    return std::find(e.begin(), e.end(), tag) != e.end();
  }
  // A line or quad of our groups; any other element of those groups is an
  // error (the groups hold nothing else).
  bool is_graded(int type, int dim, bool in_group) {
    if (!in_group) return false;
    if ((dim == 1 && type != kMshLine3) || (dim == 2 && type != kMshQuad9))
      cur_.fail(std::string("physical group ") +
                (dim == 1 ? io::kMshMidedgeGroup : io::kMshMidfaceGroup) +
                " holds elements of type " + std::to_string(type) +
                ", expected " +
                (dim == 1 ? "3-node lines (8)" : "9-node quads (10)"));
    return true;
  }
  template <class Node>
  void graded_element(int type, std::size_t at, Node&& node) {
    if (type == kMshLine3) {
      auto& l = lines_.emplace_back();
      l.pos = at;
      for (auto& v : l.nodes) v = node();
    } else {
      auto& q = quads_.emplace_back();
      q.pos = at;
      for (auto& v : q.nodes) v = node();
    }
  }

  TextCursor cur_;
  bool binary_ = false, swap_ = false;
  bool v4_ = true;
  bool have_nodes_ = false;
  io::TagMap tags_;
  std::unordered_map<std::int64_t, int> volume_phys_;
  std::array<std::int64_t, 2> graded_phys_{
      std::numeric_limits<std::int64_t>::min(),
      std::numeric_limits<std::int64_t>::min()};
  std::array<std::vector<std::int64_t>, 2> graded_entities_;
  std::vector<io::GradedLine> lines_;
  std::vector<io::GradedQuad> quads_;
  MeshContents out_;
};

}  // namespace

void write_msh(const HexMesh& m, const std::string& path,
               const WriteOptions& opt) {
  io::GradedElements g;
  if (!opt.drop_transitions && io::has_transitions(m)) {
    const std::string why = io::graded_elements(m, g);
    if (!why.empty())
      throw InvalidInput(
          path + ": .msh cannot carry this mesh's transition elements (" + why +
          "); write .tth or .vtu, or a solver deck with tthex export, or drop "
          "them (--drop-transitions)");
  }
  write_msh_impl(HexAccess{{m}}, m.points(), m.material_names(), path, g);
}

namespace io {

void write_msh_tets(const TetMesh& m, const std::string& path) {
  write_msh_impl(TetAccess{{m}}, m.points(), m.material_names(), path);
}

MeshContents read_msh(const std::string& path, std::string_view text) {
  return MshReader(path, text).read();
}

}  // namespace io
}  // namespace tthex
