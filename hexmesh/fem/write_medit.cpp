// tthex -- Medit .mesh writer: vertices (ref 1 on the boundary, 2 for a
// dependent node, 0 otherwise) and hexahedra (ref = material). Medit has no
// constraint equations: a graded mesh is written for viewing and for codes
// that tie hanging nodes themselves (docs/solvers.md).
#include "core/file_io.h"
#include "hexmesh/fem/solver_io.h"

namespace tthex {

void write_medit(const SolverMesh& s, const std::string& path) {
  AtomicWriter w(path);
  std::vector<int> ref(s.points.size(), 0);
  for (std::uint32_t i : s.boundary) ref[i] = 1;
  for (std::uint32_t i : s.hanging) ref[i] = 2;
  w << "MeshVersionFormatted 2\nDimension 3\nVertices\n"
    << s.points.size() << "\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    w << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << ref[i] << '\n';
  }
  w << "Hexahedra\n" << s.hexes.size() << "\n";
  for (std::size_t e = 0; e < s.hexes.size(); ++e) {
    for (std::uint32_t v : s.hexes[e])
      w << static_cast<unsigned long long>(v + 1) << ' ';
    w << s.materials[e] << '\n';
  }
  w << "End\n";
  w.commit();
}

}  // namespace tthex
