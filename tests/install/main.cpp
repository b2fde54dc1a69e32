// Links the installed package: dices the unit cube's 6 tets.
#include <tthex/core/hex_mesh.h>
#include <tthex/core/tet_mesh.h>
#include <tthex/hexmesh/dice.h>

#include <cstdio>

int main() {
  using namespace tthex;
  TetMesh t;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) t.add_node(Point(i, j, k));
  t.add_tet({NodeId(0), NodeId(1), NodeId(3), NodeId(7)});
  if (t.volume(TetId(0)) < 0) t.set_tet(TetId(0), {NodeId(0), NodeId(3), NodeId(1), NodeId(7)});
  HexMesh h = dice(t);
  const TopologyReport r = check_topology(h);
  std::printf("hexes %zu nodes %zu ok %d\n", h.num_cells(), h.num_nodes(), r.ok() ? 1 : 0);
  return (h.num_cells() == 4 && r.ok()) ? 0 : 1;
}
