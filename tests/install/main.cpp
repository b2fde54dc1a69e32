// Links the installed package: dices the unit cube's 6 tets.
#include <tthex/core/hex_mesh.h>
#include <tthex/core/tet_mesh.h>
#include <tthex/hexmesh/dice.h>

#include <cstdio>

int main() {
  using namespace tthex;
  TetMesh t;
  t.add_node(Point(0, 0, 0));
  t.add_node(Point(1, 0, 0));
  t.add_node(Point(0, 1, 0));
  t.add_node(Point(0, 0, 1));
  t.add_tet({NodeId(0), NodeId(1), NodeId(2), NodeId(3)});
  HexMesh h = dice(t);
  const TopologyReport r = check_topology(h);
  std::printf("hexes %zu nodes %zu ok %d\n", h.num_cells(), h.num_nodes(),
              r.ok() ? 1 : 0);
  return (h.num_cells() == 4 && r.ok()) ? 0 : 1;
}
