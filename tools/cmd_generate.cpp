// tthex generate: structured hex meshes (the thesis's plate and cylinder).
#include "core/error.h"
#include "hexmesh/generate.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"

#include <cstdio>

namespace tthex::cli {

namespace {

int run(const Args& a) {
  const std::string kind = a.positional[0], out = a.text("output");
  HexMesh m;
  if (kind == "plate") {
    m = box_mesh(6, 10, 1, 6, 10, 1);  // the thesis's 6.2 plate
  } else if (kind == "box") {
    const std::vector<long long> n =
        a.has("n") ? a.ints("n") : std::vector<long long>{4, 4, 4};
    if (n.size() != 3)
      throw UsageError("--n: box takes NX,NY,NZ, got '" + a.text("n") + "'");
    std::vector<double> size(n.begin(), n.end());  // unit cells by default
    if (a.has("size")) size = a.reals("size");
    m = box_mesh(static_cast<int>(n[0]), static_cast<int>(n[1]),
                 static_cast<int>(n[2]), size[0], size[1], size[2]);
  } else {
    const std::vector<long long> n =
        a.has("n") ? a.ints("n") : std::vector<long long>{8};
    if (n.size() != 1)
      throw UsageError(
          "--n: cylinder takes one count N (the core's N x N hexes), got '" +
          a.text("n") + "'");
    m = cylinder_mesh(a.real("radius"), a.real("height"),
                      static_cast<int>(n[0]),
                      static_cast<int>(a.integer("rings")),
                      static_cast<int>(a.integer("layers")), a.real("grading"));
  }
  const TopologyReport r = check_topology(m);
  if (!r.ok())
    throw TopologyError("generated mesh failed its check: " + r.problems[0]);
  Outputs files;
  files.write(out, [&](const std::string& tmp) {
    write_hex_mesh(m, tmp, write_options(a));
  });
  files.commit();
  std::printf("tthex generate %s: %zu hexes, %zu nodes -> %s\n", kind.c_str(),
              m.num_cells(), m.num_nodes(), out.c_str());
  return kExitOk;
}

const Register reg(Command{
    .name = "generate",
    .summary = "structured hex meshes: the thesis's plate, boxes, graded "
               "O-grid cylinders",
    .args = {{"KIND", Type::Choice,
              "plate = the thesis's 6 x 10 x 1 plate (60 hexes, 154 nodes; no "
              "options), "
              "box = a grid, cylinder = an O-grid around the z axis",
              "box|plate|cylinder"}},
    .options =
        {{.name = "output",
          .type = Type::Output,
          .meta = "OUT",
          .help = "the hex mesh to write",
          .values = ".vtu|.msh|.tth",
          .required = true},
         kAsciiOption,
         {.name = "n",
          .type = Type::Ints,
          .meta = "COUNTS",
          .help = "box: NX,NY,NZ hexes (default 4,4,4); cylinder: N, the "
                  "core's N x N "
                  "hexes (default 8)",
          .min = 1,
          .max = 10000,
          .only_for = "box|cylinder"},
         {.name = "size",
          .type = Type::Reals,
          .meta = "LX,LY,LZ",
          .help = "the box's edge lengths (default: unit hexes, NX,NY,NZ)",
          .min = 0,
          .min_open = true,
          .count = 3,
          .only_for = "box"},
         {.name = "radius",
          .type = Type::Real,
          .meta = "R",
          .help = "the cylinder's radius",
          .def = "1",
          .min = 0,
          .min_open = true,
          .only_for = "cylinder"},
         {.name = "height",
          .type = Type::Real,
          .meta = "H",
          .help = "the cylinder's height",
          .def = "4",
          .min = 0,
          .min_open = true,
          .only_for = "cylinder"},
         {.name = "rings",
          .type = Type::Int,
          .meta = "NR",
          .help = "hex rings between the core and the wall",
          .def = "6",
          .min = 1,
          .max = 10000,
          .only_for = "cylinder"},
         {.name = "layers",
          .type = Type::Int,
          .meta = "NZ",
          .help = "hex layers along z",
          .def = "19",
          .min = 1,
          .max = 100000,
          .only_for = "cylinder"},
         {.name = "grading",
          .type = Type::Real,
          .meta = "G",
          .help = "growth of the radial spacing per ring towards the wall",
          .def = "1.15",
          .min = 0,
          .min_open = true,
          .only_for = "cylinder"}},
    .run = run});

}  // namespace

}  // namespace tthex::cli
