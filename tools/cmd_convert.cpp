// tthex convert IN OUT -- any mesh format read -> any written.
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"

#include <chrono>
#include <cstdio>

namespace tthex::cli {

namespace {

int run(const Args& a) {
  const std::string& in = a.positional[0];
  const std::string& out = a.positional[1];
  Outputs files;
  const auto t0 = std::chrono::steady_clock::now();
  MeshFile f = read_mesh(in);
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t nodes = 0, cells = 0, transition = 0;
  NonConformity nonconforming;
  const char* kind = "hexes";
  if (f.tets) {
    kind = "tets";
    nodes = f.tets->num_nodes();
    cells = f.tets->num_tets();
    if (extension(out) == ".tth")
      throw InvalidInput(
          in + ": holds tets; .tth holds hex meshes only (use .vtu or .msh)");
    files.write(out, [&](const std::string& tmp) {
      write_tet_mesh(*f.tets, tmp, write_options(a).vtu_ascii);
    });
  } else {
    HexMesh& m = *f.hexes;
    m.build_adjacency();
    nonconforming = find_nonconforming_faces(m);
    nodes = m.num_nodes();
    cells = m.num_cells();
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      if (m.is_alive(CellId(c)) && m.is_transition(CellId(c))) ++transition;
    const WriteOptions wo = write_options(a);
    files.write(out,
                [&](const std::string& tmp) { write_hex_mesh(m, tmp, wo); });
  }
  files.commit();
  const auto t2 = std::chrono::steady_clock::now();
  const double tr = std::chrono::duration<double>(t1 - t0).count();
  const double tw = std::chrono::duration<double>(t2 - t1).count();
  if (a.has("json")) {
    Json j;
    j.add("input", in).add("output", out).add("kind", kind);
    j.add("nodes", nodes).add("cells", cells).add("transition", transition);
    j.add("nonconforming_faces", nonconforming.faces);
    j.add("read_seconds", tr).add("write_seconds", tw);
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("%s -> %s: %zu nodes, %zu %s", in.c_str(), out.c_str(), nodes,
                cells, kind);
    if (transition) std::printf(" (%zu transition)", transition);
    std::printf("; read %.2f s, write %.2f s\n", tr, tw);
    if (nonconforming.faces)
      std::printf("warning: %s is non-conforming (%zu faces): %s\n", in.c_str(),
                  nonconforming.faces, nonconforming.first.c_str());
    if (transition && a.has("drop-transitions") && extension(out) != ".tth")
      std::printf(
          "warning: --drop-transitions: %s holds the corners of the %zu "
          "transition "
          "elements only; it is non-conforming\n",
          out.c_str(), transition);
  }
  return kExitOk;
}

const Register reg(Command{
    .name = "convert",
    .summary = "any mesh format read -> .vtu, .msh or .tth, by extension",
    .args = {{"IN", Type::Input, "a hex or tet mesh (.tth: hexes only)",
              kMeshFormats},
             {"OUT", Type::Output, "the mesh to write (.tth: hexes only)",
              ".vtu|.msh|.tth"}},
    .options = {{.name = "json",
                 .help =
                     "print the summary as JSON on stdout instead of a line"},
                kDropTransitionsOption,
                kAsciiOption},
    .run = run});

}  // namespace

}  // namespace tthex::cli
