// tthex verify: the patch test with the transition element
// (hexmesh/fem/verify.h).
#include "core/error.h"
#include "core/progress.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/fem/verify.h"
#include "hexmesh/io/mesh_io.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <cstdio>

namespace tthex::cli {

namespace {

Json patch_json(const PatchResult& r) {
  Json j;
  j.add("dofs", r.dofs)
      .add("free_dofs", r.free_dofs)
      .add("max_error", r.max_error)
      .add("max_value", r.max_value)
      .add("rel_error", r.rel_error)
      .add("max_gradient_error", r.max_gradient_error)
      .add("iterations", r.iterations)
      .add("seconds", r.seconds);
  return j;
}

int run(const Args& a) {
  const std::string in = a.positional[0];
  VerifyOptions opt;
  const std::string solver = a.text("solver");
  if (solver == "cg")
    opt.solver = VerifyOptions::Solver::ConjugateGradient;
  else if (solver == "direct")
    opt.solver = VerifyOptions::Solver::Direct;
  opt.free_z = a.has("free-z");
  opt.check_mesh = !a.has("no-check");
  opt.poisson = a.real("poisson");
  opt.heat = !a.has("elasticity-only");
  opt.elasticity = !a.has("heat-only");
  if (a.has("heat-only") && a.has("poisson"))
    throw UsageError(
        "--poisson is for the elasticity test, which --heat-only leaves out");
  const double tol = a.real("tol");
  Outputs files;
  Summary sum;
  std::printf("tthex verify %s\n", in.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  m.build_adjacency();
  sum.stage("read", t.seconds(),
            std::to_string(m.num_cells()) + " hexes, " +
                std::to_string(m.num_nodes()) + " nodes");
  Timer tv;
  const VerifyReport r = verify_patch(m, opt);
  sum.stage("patch test", tv.seconds(),
            std::to_string(r.transition_cells) + " transition elements, " +
                std::to_string(r.hanging_nodes) + " nodes in optional slots, " +
                std::to_string(r.quadrature_points) + " quadrature points");
  std::printf("  nodes %zu, boundary %zu, fixed %zu%s\n", r.nodes,
              r.boundary_nodes, r.fixed_nodes,
              opt.free_z ? " (+-z faces free)" : "");
  auto line = [](const char* what, const PatchResult& p) {
    if (!p.run) return;
    std::printf(
        "  %-10s dofs %zu (free %zu)  max nodal error %.3e of %.3e = %.3e "
        "relative, "
        "at node %lld, gradient error %.3e, %.3f s%s\n",
        what, p.dofs, p.free_dofs, p.max_error, p.max_value, p.rel_error,
        p.worst_node.is_valid() ? static_cast<long long>(p.worst_node.idx()) + 1
                                : 0LL,
        p.max_gradient_error, p.seconds,
        p.iterations
            ? (" (" + std::to_string(p.iterations) + " CG iterations)").c_str()
            : "");
  };
  line("heat", r.heat);
  line("elasticity", r.elasticity);
  if (const std::string why = nothing_solved(r, opt, "--free-z"); !why.empty())
    throw InvalidInput(in + ": " + why);
  const bool pass = r.worst() <= tol;
  std::printf("  patch test %s (tolerance %.1e)\n", pass ? "PASSED" : "FAILED",
              tol);
  if (a.has("json")) {
    sum.json()
        .add("input", in)
        .add("hexes", r.cells)
        .add("transition_elements", r.transition_cells)
        .add("nodes", r.nodes)
        .add("boundary_nodes", r.boundary_nodes)
        .add("fixed_nodes", r.fixed_nodes)
        .add("slot_nodes", r.hanging_nodes)
        .add("free_z", opt.free_z)
        .add_raw("heat", patch_json(r.heat).str(2))
        .add_raw("elasticity", patch_json(r.elasticity).str(2))
        .add("rel_error", r.worst())
        .add("tolerance", tol)
        .add("passed", pass);
    sum.write_json(files, a.text("json"));
  }
  files.commit();
  return pass ? kExitOk : kExitVerifyFailed;
}

const Register reg(Command{
    .name = "verify",
    .summary = "the patch test with the transition elements themselves (heat "
               "and linear "
               "elasticity); exit 3 when it fails",
    .args = {{"FILE", Type::Input, "a hex mesh (transition elements included)",
              kHexFormats}},
    .options =
        {{.name = "solver",
          .type = Type::Choice,
          .meta = "HOW",
          .help = "direct = sparse LDL^T, cg = conjugate gradients, auto = "
                  "direct up to "
                  "20,000 free dofs",
          .def = "auto",
          .values = "auto|direct|cg"},
         {.name = "free-z",
          .help = "impose the field on the side faces only and leave the +-z "
                  "faces free "
                  "(plane stress): for plates one element thick"},
         {.name = "tol",
          .type = Type::Real,
          .meta = "T",
          .help =
              "the largest nodal error allowed, relative to the largest value",
          .def = "1e-9",
          .min = 0,
          .max = 1,
          .min_open = true,
          .max_open = true},
         {.name = "heat-only", .help = "run the heat conduction test only"},
         {.name = "elasticity-only",
          .help = "run the linear elasticity test only"},
         {.name = "poisson",
          .type = Type::Real,
          .meta = "NU",
          .help = "Poisson's ratio of the elasticity test (E = 1)",
          .def = "0.3",
          .min = -1,
          .max = 0.5,
          .min_open = true,
          .max_open = true},
         {.name = "no-check",
          .help = "run even on a mesh that fails the solver-mesh check "
                  "(inverted elements, "
                  "broken grading), to see what it does to the test"},
         {.name = "json",
          .type = Type::Output,
          .meta = "FILE",
          .help = "also write the results as JSON (keys in docs/cli.md)"}},
    .exclusive = {{"heat-only", "elasticity-only"}},
    .run = run});

}  // namespace

}  // namespace tthex::cli
