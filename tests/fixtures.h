// Procedural fixtures shared by the tests (pmp's helpers.h); hex grids come
// from the library's generator, box_mesh() (hexmesh/generate.h).
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

namespace tthex::test {

//! The unit cube split into 6 positively oriented tets (Kuhn/Freudenthal),
//! which conform across the cube's faces.
inline TetMesh cube_tets(double h = 1.0) {
  TetMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.add_node(Point(i * h, j * h, k * h));
  auto v = [](int i, int j, int k) { return NodeId(k * 4 + j * 2 + i); };
  // paths from (0,0,0) to (1,1,1) along the 6 axis permutations
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                           {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    int x[3] = {0, 0, 0};
    TetCorners t;
    t[0] = v(0, 0, 0);
    for (int s = 0; s < 3; ++s) {
      x[p[s]] = 1;
      t[s + 1] = v(x[0], x[1], x[2]);
    }
    if (tet_volume(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) <
        0)
      std::swap(t[2], t[3]);
    m.add_tet(t);
  }
  return m;
}

}  // namespace tthex::test
