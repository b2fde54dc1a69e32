// tthex -- TetGen .node/.ele/.face reader (TetGen 1.5 file formats).
#include "core/file_io.h"
#include "tetmesh/read_text_detail.h"

#include <cmath>
#include <filesystem>

namespace tthex {

using tetio::Builder;
using tetio::Tokens;

namespace {

void end_of_record(Tokens& t, const char* what) {
  if (!t.line_done()) {
    const std::string_view extra = t.next();
    t.fail(std::string(what) + " has more fields than the header announces ('" +
           tetio::printable(extra) + "')");
  }
}

int material_of(double attr, const Tokens& t) {
  if (!(std::fabs(attr) < 2.0e9))
    t.fail("region attribute " + std::to_string(attr) + " out of range");
  const double r = std::round(attr);
  return static_cast<int>(r);
}

}  // namespace

TetFile read_tetgen(const std::string& node_path, std::string_view node_text,
                    const std::string& ele_path, std::string_view ele_text) {
  Builder b(node_path);
  {
    Tokens t(node_text, node_path, '#');
    const std::int64_t n = t.integer("number of nodes");
    if (n == 0) t.fail("0 nodes: points in a .poly file are not read");
    t.check_count(n, 8, "node");
    t.integer("dimension", 3, 3);
    const std::int64_t nattr = t.integer("number of node attributes", 0, 1000);
    const std::int64_t nbm = t.integer("number of boundary markers", 0, 1);
    end_of_record(t, "the .node header");
    b.reserve_nodes(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t id = t.integer("node id");
      const std::size_t line = t.line();
      Point p;
      p[0] = t.real("x coordinate");
      p[1] = t.real("y coordinate");
      p[2] = t.real("z coordinate");
      for (std::int64_t k = 0; k < nattr; ++k) t.real("node attribute");
      if (nbm) t.integer("boundary marker");
      end_of_record(t, "node line");
      b.add_node(id, p, line);
    }
    if (!t.next().empty())
      t.fail("more node lines than the " + std::to_string(n) +
             " the header announces");
  }
  Builder& out = b;
  {
    Tokens t(ele_text, ele_path, '#');
    const std::int64_t n = t.integer("number of tets");
    t.check_count(n, 8, "tet");
    const std::int64_t k = t.integer("nodes per tet");
    if (k != 4 && k != 10)
      t.fail("nodes per tet must be 4 or 10, found " + std::to_string(k));
    const std::int64_t nattr =
        t.integer("number of region attributes", 0, 1000);
    end_of_record(t, "the .ele header");
    // errors in the .ele name the .ele file (Tokens t), not the Builder's
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t id = t.integer("tet id");
      const std::size_t line = t.line();
      try {
        out.check_elem_id(id, line);
      } catch (const InvalidInput&) {
        t.fail("duplicate or negative tet id " + std::to_string(id));
      }
      std::array<std::uint32_t, 4> q{};
      for (std::int64_t a = 0; a < k; ++a) {
        const std::int64_t v = t.integer("node id");
        if (!out.has_node(v))
          t.fail("tet " + std::to_string(id) + " names missing node " +
                 std::to_string(v));
        if (a < 4)
          q[static_cast<std::size_t>(a)] = out.node(v, id, line);
        else
          out.add_midside(v);
      }
      int mat = 0;
      for (std::int64_t a = 0; a < nattr; ++a) {
        const double attr = t.real("region attribute");
        if (a == 0) mat = material_of(attr, t);
      }
      end_of_record(t, "tet line");
      if (k == 10) ++out.out().quadratic_tets;
      out.add_tet(id, q, mat, line);
    }
    if (!t.next().empty())
      t.fail("more tet lines than the " + std::to_string(n) +
             " the header announces");
  }
  return out.take("tetgen");
}

std::size_t check_tetgen_faces(const TetFile& f, const std::string& path,
                               std::string_view text) {
  std::unordered_map<std::int64_t, bool> ids;
  ids.reserve(f.node_ids.size());
  for (std::int64_t id : f.node_ids) ids.emplace(id, true);
  Tokens t(text, path, '#');
  const std::int64_t n = t.integer("number of faces");
  t.check_count(n, 8, "face");
  const std::int64_t nbm = t.integer("number of boundary markers", 0, 1);
  end_of_record(t, "the .face header");
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t id = t.integer("face id");
    for (int a = 0; a < 3; ++a) {
      const std::int64_t v = t.integer("node id");
      if (!ids.count(v))
        t.fail("face " + std::to_string(id) + " names missing node " +
               std::to_string(v));
    }
    // quadratic meshes (-o2) list the 3 midside nodes after the corners
    if (f.quadratic_tets)
      for (int a = 0; a < 3; ++a) t.integer("midside node id");
    if (nbm) t.integer("boundary marker");
    end_of_record(t, "face line");
  }
  if (!t.next().empty())
    t.fail("more face lines than the " + std::to_string(n) +
           " the header announces");
  return static_cast<std::size_t>(n);
}

}  // namespace tthex
