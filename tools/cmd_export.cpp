// tthex export: solver decks (.inp, .k, .exo, .mesh), hexmesh/fem/solver_io.h.
#include "core/error.h"
#include "core/file_io.h"
#include "core/progress.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <cstdio>

namespace tthex::cli {

namespace {

int run(const Args& a) {
  const std::string in = a.positional[0], out = a.text("output");
  const std::string e = extension(out);
#if !defined(TTHEX_HAVE_EXODUS)
  if (e == ".exo" || e == ".e")
    throw BackendError(
        out +
        ": this tthex was built without Exodus II (install Debian "
        "libexodusii-dev and build again)");
#endif
  SolverWriteOptions opt;
  const std::string tr = a.text("transition");
  if (tr == "exact") opt.transition = TransitionExport::Exact;
  opt.equations = !a.has("no-equations");
  opt.young = a.real("young");
  opt.poisson = a.real("poisson");
  if (e != ".inp" && e != ".k" && e != ".key")
    for (const char* o : {"young", "poisson", "no-equations"})
      if (a.has(o))
        throw UsageError(std::string("--") + o +
                         " applies to .inp and .k decks only (" + e +
                         " has no materials and no equations)");
  Outputs files;
  Summary sum;
  std::printf("tthex export %s -> %s\n", in.c_str(), out.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  m.build_adjacency();
  sum.stage("read", t.seconds(),
            std::to_string(m.num_cells()) + " hexes, " +
                std::to_string(m.num_nodes()) + " nodes");
  Timer tm;
  const SolverMesh s = make_solver_mesh(m, opt.transition);
  sum.stage("model", tm.seconds(),
            std::to_string(s.hexes.size()) + " hexes, " +
                std::to_string(s.points.size()) + " nodes, " +
                std::to_string(s.equations.size()) + " tied nodes (" + tr +
                ")");
  Timer tw;
  files.write(out, [&](const std::string& tmp) {
    if (e == ".inp")
      write_inp(s, tmp, opt);
    else if (e == ".k" || e == ".key")
      write_k(s, tmp, opt);
    else if (e == ".mesh")
      write_medit(s, tmp);
    else
      write_exo(s, tmp);
  });
  sum.stage("write", tw.seconds(), out);
  if ((e == ".mesh" || e == ".exo" || e == ".e") && !s.equations.empty())
    std::printf(
        "  note: %s has no constraint equations; %zu tied nodes are in node "
        "set HANGING\n",
        e.c_str(), s.equations.size());
  if (a.has("json")) {
    sum.json()
        .add("input", in)
        .add("output", out)
        .add("transition", tr)
        .add("hexes", s.hexes.size())
        .add("nodes", s.points.size())
        .add("transition_elements", s.transition_cells)
        .add("tied_nodes", s.equations.size())
        .add("boundary_nodes", s.boundary.size())
        .add("equations_written", opt.equations);
    sum.write_json(files, a.text("json"));
  }
  files.commit();
  return kExitOk;
}

const Register reg(Command{
    .name = "export",
    .summary = "solver decks: Abaqus/CalculiX .inp, LS-DYNA .k, Exodus II "
               ".exo, Medit .mesh",
    .args = {{"IN", Type::Input, "a hex mesh (transition elements included)",
              kHexFormats}},
    .options =
        {{.name = "output",
          .type = Type::Output,
          .meta = "OUT",
          .help = "the deck to write",
          .values = ".inp|.k|.key|.exo|.e|.mesh",
          .required = true},
         kTransitionOption,
         {.name = "young",
          .type = Type::Real,
          .meta = "E",
          .help = "Young's modulus written for every material (.inp, .k)",
          .def = "210000",
          .min = 0,
          .min_open = true},
         {.name = "poisson",
          .type = Type::Real,
          .meta = "NU",
          .help = "Poisson's ratio written for every material (.inp, .k)",
          .def = "0.3",
          .min = -1,
          .max = 0.5,
          .min_open = true,
          .max_open = true},
         {.name = "no-equations",
          .help = "leave out the hanging-node equations of .inp and .k (a deck "
                  "that "
                  "fails the patch test: for tests only)"},
         {.name = "json",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the summary as JSON (keys in docs/cli.md)"}},
    .run = run});

}  // namespace

}  // namespace tthex::cli
