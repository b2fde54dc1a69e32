// tthex generate: structured hex meshes (the thesis's plate and cylinder).
#include "core/error.h"
#include "hexmesh/generate.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"

#include <cstdio>

namespace tthex::cli {

namespace {

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2,
                       {"output", "n", "size", "radius", "height", "rings",
                        "layers", "grading"},
                       {});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput("usage: tthex generate box|plate|cylinder -o OUT [options]");
  const std::string kind = a.positional[0];
  HexMesh m;
  if (kind == "plate") {
    m = box_mesh(6, 10, 1, 6, 10, 1);  // the thesis's 6.2 plate
  } else if (kind == "box") {
    const std::string n = a.get("n", "4,4,4"), sz = a.get("size", "");
    int nx = 0, ny = 0, nz = 0;
    if (std::sscanf(n.c_str(), "%d,%d,%d", &nx, &ny, &nz) != 3)
      throw InvalidInput("--n: expected NX,NY,NZ, got '" + n + "'");
    double lx = nx, ly = ny, lz = nz;
    if (!sz.empty() && std::sscanf(sz.c_str(), "%lf,%lf,%lf", &lx, &ly, &lz) != 3)
      throw InvalidInput("--size: expected LX,LY,LZ, got '" + sz + "'");
    m = box_mesh(nx, ny, nz, lx, ly, lz);
  } else if (kind == "cylinder") {
    m = cylinder_mesh(a.number("radius", 1), a.number("height", 4),
                      static_cast<int>(a.integer("n", 8)),
                      static_cast<int>(a.integer("rings", 6)),
                      static_cast<int>(a.integer("layers", 19)),
                      a.number("grading", 1.15));
  } else {
    throw InvalidInput("generate: unknown kind '" + kind + "' (box, plate, cylinder)");
  }
  const TopologyReport r = check_topology(m);
  if (!r.ok()) throw TopologyError("generated mesh failed its check: " + r.problems[0]);
  write_hex_mesh(m, a.get("output"));
  std::printf("tthex generate %s: %zu hexes, %zu nodes -> %s\n", kind.c_str(),
              m.num_cells(), m.num_nodes(), a.get("output").c_str());
  return 0;
}

const Register reg("generate", run,
                   "generate box|plate|cylinder -o OUT [--n NX,NY,NZ] [--size LX,LY,LZ] "
                   "[--radius R --height H --n N --rings NR --layers NZ --grading G]");

}  // namespace

}  // namespace tthex::cli
