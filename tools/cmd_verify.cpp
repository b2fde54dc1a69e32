// tthex verify: the patch test with the transition element (hexmesh/fem/verify.h).
#include "core/error.h"
#include "core/progress.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/fem/verify.h"
#include "tools/cli.h"
#include "tools/summary.h"

#include <cstdio>

namespace tthex::cli {

namespace {

Json patch_json(const PatchResult& r) {
  Json j;
  j.add("dofs", r.dofs).add("free_dofs", r.free_dofs).add("max_error", r.max_error)
      .add("max_value", r.max_value).add("rel_error", r.rel_error)
      .add("max_gradient_error", r.max_gradient_error).add("iterations", r.iterations)
      .add("seconds", r.seconds);
  return j;
}

int run(int argc, char** argv) {
  const Args a = parse(argc, argv, 2, {"solver", "tol", "json", "poisson"},
                       {"free-z", "heat-only", "elasticity-only", "no-check"});
  if (a.positional.size() != 1)
    throw InvalidInput("usage: tthex verify FILE [--solver auto|direct|cg] [--free-z] [--tol T] [--json OUT]");
  const std::string in = a.positional[0];
  VerifyOptions opt;
  const std::string solver = a.get("solver", "auto");
  if (solver == "cg")
    opt.solver = VerifyOptions::Solver::ConjugateGradient;
  else if (solver == "direct")
    opt.solver = VerifyOptions::Solver::Direct;
  else if (solver != "auto")
    throw InvalidInput("--solver: expected auto, direct or cg, got '" + solver + "'");
  opt.free_z = a.has("free-z");
  opt.check_mesh = !a.has("no-check");
  opt.poisson = a.number("poisson", opt.poisson);
  opt.heat = !a.has("elasticity-only");
  opt.elasticity = !a.has("heat-only");
  const double tol = a.number("tol", 1e-9);
  Summary sum;
  std::printf("tthex verify %s\n", in.c_str());
  Timer t;
  HexMesh m = read_hex_mesh(in);
  m.build_adjacency();
  sum.stage("read", t.seconds(), std::to_string(m.num_cells()) + " hexes, " +
                                     std::to_string(m.num_nodes()) + " nodes");
  Timer tv;
  const VerifyReport r = verify_patch(m, opt);
  sum.stage("patch test", tv.seconds(),
            std::to_string(r.transition_cells) + " transition elements, " +
                std::to_string(r.hanging_nodes) + " nodes in optional slots, " +
                std::to_string(r.quadrature_points) + " quadrature points");
  std::printf("  nodes %zu, boundary %zu, fixed %zu%s\n", r.nodes, r.boundary_nodes, r.fixed_nodes,
              opt.free_z ? " (+-z faces free)" : "");
  auto line = [](const char* what, const PatchResult& p) {
    if (!p.run) return;
    std::printf("  %-10s dofs %zu (free %zu)  max nodal error %.3e of %.3e = %.3e relative, "
                "at node %lld, gradient error %.3e, %.3f s%s\n",
                what, p.dofs, p.free_dofs, p.max_error, p.max_value, p.rel_error,
                p.worst_node.is_valid() ? static_cast<long long>(p.worst_node.idx()) + 1 : 0LL,
                p.max_gradient_error, p.seconds,
                p.iterations ? (" (" + std::to_string(p.iterations) + " CG iterations)").c_str() : "");
  };
  line("heat", r.heat);
  line("elasticity", r.elasticity);
  const bool pass = r.worst() <= tol && r.heat.free_dofs + r.elasticity.free_dofs > 0;
  if (r.heat.free_dofs + r.elasticity.free_dofs == 0)
    std::printf("  every node is fixed: the test is empty (a plate one element thick? use --free-z)\n");
  std::printf("  patch test %s (tolerance %.1e)\n", pass ? "PASSED" : "FAILED", tol);
  if (a.has("json")) {
    sum.json().add("input", in).add("hexes", r.cells).add("transition_elements", r.transition_cells)
        .add("nodes", r.nodes).add("boundary_nodes", r.boundary_nodes).add("fixed_nodes", r.fixed_nodes)
        .add("slot_nodes", r.hanging_nodes).add("free_z", opt.free_z)
        .add_raw("heat", patch_json(r.heat).str(2))
        .add_raw("elasticity", patch_json(r.elasticity).str(2))
        .add("rel_error", r.worst()).add("tolerance", tol).add("passed", pass);
    sum.write_json(a.get("json"));
  }
  return pass ? 0 : 3;
}

const Register reg("verify", run,
                   "verify FILE [--solver auto|direct|cg] [--free-z] [--heat-only|--elasticity-only] "
                   "[--poisson NU] [--tol T] [--no-check] [--json OUT]   (patch test; exit 3 when it fails)");

}  // namespace

}  // namespace tthex::cli
