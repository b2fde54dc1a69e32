// tthex -- Medit .mesh reader (ASCII; the INRIA libMeshb keywords that
// gmsh, CGAL, libigl, meshio and TetGen -g write).
#include "tetmesh/read_text_detail.h"

#include <limits>

namespace tthex {

using tetio::Builder;
using tetio::Tokens;

namespace {

// Sections skipped with their number of fields per record.
int skipped_fields(const std::string& kw) {
  static const std::pair<const char*, int> table[] = {
      {"EDGES", 3},
      {"TRIANGLES", 4},
      {"QUADRILATERALS", 5},
      {"HEXAHEDRA", 9},
      {"PRISMS", 7},
      {"PYRAMIDS", 6},
      {"CORNERS", 1},
      {"RIDGES", 1},
      {"REQUIREDVERTICES", 1},
      {"REQUIREDEDGES", 1},
      {"REQUIREDTRIANGLES", 1},
      {"REQUIREDQUADRILATERALS", 1},
      {"NORMALS", 3},
      {"TANGENTS", 3},
      {"NORMALATVERTICES", 2},
      {"NORMALATTRIANGLEVERTICES", 3},
      {"TANGENTATEDGES", 3},
      {"TETRAHEDRAP2", 11},
      {"TRIANGLESP2", 7},
      {"EDGESP2", 4},
      {"SUBDOMAINFROMMESH", 4},
      {"VERTEXONGEOMETRICVERTEX", 2},
  };
  for (const auto& [k, n] : table)
    if (kw == k) return n;
  return -1;
}

bool is_element_section(const std::string& kw) {
  return kw == "EDGES" || kw == "TRIANGLES" || kw == "QUADRILATERALS" ||
         kw == "HEXAHEDRA" || kw == "PRISMS" || kw == "PYRAMIDS" ||
         kw == "TETRAHEDRAP2" || kw == "TRIANGLESP2" || kw == "EDGESP2";
}

}  // namespace

TetFile read_medit(const std::string& path, std::string_view text) {
  Builder b(path);
  Tokens t(text, path, '#');
  const std::string first = tetio::upper(t.require("MeshVersionFormatted"));
  if (first != "MESHVERSIONFORMATTED")
    t.fail("expected 'MeshVersionFormatted', found '" +
           tetio::printable(first) + "' (binary .meshb is not read)");
  t.integer("mesh version", 1, 4);
  bool dim_seen = false, end_seen = false;
  std::int64_t nodes = 0;
  for (std::string_view tok = t.next(); !tok.empty(); tok = t.next()) {
    const std::string kw = tetio::upper(tok);
    if (kw == "END") {
      end_seen = true;
      break;
    }
    if (kw == "DIMENSION") {
      t.integer("dimension", 3, 3);
      dim_seen = true;
    } else if (kw == "VERTICES") {
      if (!dim_seen) t.fail("Vertices before Dimension");
      if (nodes) t.fail("a second Vertices section");
      const std::int64_t n = t.integer("number of vertices");
      t.check_count(n, 8, "vertex");
      b.reserve_nodes(static_cast<std::size_t>(n));
      for (std::int64_t i = 0; i < n; ++i) {
        Point p;
        p[0] = t.real("x coordinate");
        const std::size_t line = t.line();
        p[1] = t.real("y coordinate");
        p[2] = t.real("z coordinate");
        t.integer("vertex reference");
        b.add_node(i + 1, p, line);
      }
      nodes = n;
      if (!n) t.fail("Vertices section with 0 vertices");
    } else if (kw == "TETRAHEDRA") {
      if (!nodes) t.fail("Tetrahedra before Vertices");
      const std::int64_t n = t.integer("number of tetrahedra");
      t.check_count(n, 10, "tetrahedron");
      for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t id =
            static_cast<std::int64_t>(b.out().tets.size()) + 1;
        std::array<std::uint32_t, 4> q{};
        std::size_t line = 0;
        for (std::size_t a = 0; a < 4; ++a) {
          const std::int64_t v = t.integer("vertex index");
          if (a == 0) line = t.line();
          if (v < 1 || v > nodes)
            t.fail("tetrahedron " + std::to_string(id) +
                   " names missing vertex " + std::to_string(v) +
                   " (there are " + std::to_string(nodes) + ")");
          q[a] = b.node(v, id, t.line());
        }
        const std::int64_t ref =
            t.integer("tetrahedron reference", std::numeric_limits<int>::min(),
                      std::numeric_limits<int>::max());
        b.add_tet(id, q, static_cast<int>(ref), line);
      }
    } else {
      const int k = skipped_fields(kw);
      if (k < 0)
        t.fail("unknown Medit keyword '" + tetio::printable(tok) + "'");
      const std::int64_t n = t.integer("number of records");
      t.check_count(n, static_cast<std::size_t>(2 * k), "record");
      for (std::int64_t i = 0; i < n; ++i)
        for (int f = 0; f < k; ++f) t.real("field");
      if (is_element_section(kw))
        b.out().skipped_elements += static_cast<std::size_t>(n);
    }
  }
  if (!end_seen)
    t.fail("unexpected end of file, expected a section or 'End' (truncated?)");
  if (!nodes) t.fail("no Vertices section");
  return b.take("medit");
}

}  // namespace tthex
