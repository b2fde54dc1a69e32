// tthex export: solver decks (.inp, .k, .exo, .mesh), hexmesh/fem/solver_io.h.
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/fem/solver_io.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <cstdio>

namespace tthex::cli {

namespace {

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2, {"output", "transition", "young", "poisson", "json"},
                       {"no-equations"});
  if (a.positional.size() != 1 || !a.has("output"))
    throw InvalidInput(
        "usage: tthex export IN -o OUT.inp|.k|.exo|.mesh [--transition constraints|exact]");
  const std::string in = a.positional[0], out = a.get("output");
  if (!is_solver_extension(extension(out)))
    throw InvalidInput(out + ": unknown solver format '" + extension(out) +
                       "' (use .inp, .k, .exo or .mesh)");
  SolverWriteOptions opt;
  const std::string tr = a.get("transition", "constraints");
  if (tr == "exact")
    opt.transition = TransitionExport::Exact;
  else if (tr != "constraints")
    throw InvalidInput("--transition: expected constraints or exact, got '" + tr + "'");
  opt.equations = !a.has("no-equations");
  opt.young = a.number("young", opt.young);
  opt.poisson = a.number("poisson", opt.poisson);
  Summary sum;
  std::printf("tthex export %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  m.build_adjacency();
  sum.stage("read", t.seconds(), std::to_string(m.num_cells()) + " hexes, " +
                                     std::to_string(m.num_nodes()) + " nodes");
  Timer tm;
  const SolverMesh s = make_solver_mesh(m, opt.transition);
  sum.stage("model", tm.seconds(),
            std::to_string(s.hexes.size()) + " hexes, " + std::to_string(s.points.size()) +
                " nodes, " + std::to_string(s.equations.size()) + " tied nodes (" + tr + ")");
  Timer tw;
  const std::string e = extension(out);
  if (e == ".inp")
    write_inp(s, out, opt);
  else if (e == ".k" || e == ".key")
    write_k(s, out, opt);
  else if (e == ".mesh")
    write_medit(s, out);
  else
    write_exo(s, out);
  sum.stage("write", tw.seconds(), out);
  if ((e == ".mesh" || e == ".exo" || e == ".e") && !s.equations.empty())
    std::printf("  note: %s has no constraint equations; %zu tied nodes are in node set HANGING\n",
                e.c_str(), s.equations.size());
  if (a.has("json")) {
    sum.json().add("input", in).add("output", out).add("transition", tr)
        .add("hexes", s.hexes.size()).add("nodes", s.points.size())
        .add("transition_elements", s.transition_cells).add("tied_nodes", s.equations.size())
        .add("boundary_nodes", s.boundary.size()).add("equations_written", opt.equations);
    sum.write_json(a.get("json"));
  }
  return 0;
}

const Register reg("export", run,
                   "export IN -o OUT.inp|.k|.exo|.mesh [--transition constraints|exact] "
                   "[--young E] [--poisson NU] [--no-equations] [--json OUT]");

}  // namespace

}  // namespace tthex::cli
