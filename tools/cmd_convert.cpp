// tthex convert IN OUT -- any mesh format read -> any written.
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/mesh_io.h"
#include "tools/cli.h"

#include <chrono>
#include <cstdio>

namespace {

int run(int argc, char** argv) {
  const tthex::cli::Args a = tthex::cli::parse(argc, argv, 2, {}, {"json", "drop-transitions"});
  if (a.positional.size() != 2)
    throw tthex::InvalidInput("convert needs IN and OUT (tthex convert IN OUT)");
  const std::string& in = a.positional[0];
  const std::string& out = a.positional[1];
  const auto t0 = std::chrono::steady_clock::now();
  tthex::MeshFile f = tthex::read_mesh(in);
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t nodes = 0, cells = 0, transition = 0;
  tthex::NonConformity nonconforming;
  const char* kind = "hexes";
  if (f.tets) {
    kind = "tets";
    nodes = f.tets->num_nodes();
    cells = f.tets->num_tets();
    tthex::write_tet_mesh(*f.tets, out);
  } else {
    tthex::HexMesh& m = *f.hexes;
    m.build_adjacency();
    nonconforming = tthex::find_nonconforming_faces(m);
    nodes = m.num_nodes();
    cells = m.num_cells();
    for (std::size_t c = 0; c < m.num_cell_slots(); ++c)
      if (m.is_alive(tthex::CellId(c)) && m.is_transition(tthex::CellId(c)))
        ++transition;
    tthex::WriteOptions wo;
    wo.drop_transitions = a.has("drop-transitions");
    tthex::write_hex_mesh(m, out, wo);
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double tr = std::chrono::duration<double>(t1 - t0).count();
  const double tw = std::chrono::duration<double>(t2 - t1).count();
  if (a.has("json")) {
    tthex::cli::Json j;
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
    if (transition && a.has("drop-transitions") && tthex::extension(out) != ".tth")
      std::printf("warning: --drop-transitions: %s holds the corners of the %zu transition "
                  "elements only; it is non-conforming\n", out.c_str(), transition);
  }
  return 0;
}

tthex::cli::Register reg("convert", run,
                         "convert IN OUT [--json] [--drop-transitions]   mesh file conversion "
                         "(.vtu .msh .tth; tets or hexes)");

}  // namespace
