#include "hexmesh/fem/verify.h"

#include "core/error.h"
#include "core/reference_hex.h"
#include "hexmesh/element/shape.h"
#include "hexmesh/fem/solver_io.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <chrono>
#include <functional>

namespace tthex {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;

// The linear fields of the patch tests, in coordinates scaled to the mesh:
// x' = (x - centre) / size.
struct Fields {
  Point centre;
  double size = 1;
  Eigen::Matrix3d g;  // elasticity: u = u0 + g x'
  Point u0;
  Point tg;  // heat: T = 1 + tg . x'
  Fields(const HexMesh& m, const VerifyOptions& opt) {
    Point lo = Point::Constant(1e300), hi = Point::Constant(-1e300);
    for (std::size_t v = 0; v < m.num_node_slots(); ++v)
      if (m.is_alive(NodeId(v))) {
        lo = lo.cwiseMin(m.point(NodeId(v)));
        hi = hi.cwiseMax(m.point(NodeId(v)));
      }
    centre = 0.5 * (lo + hi);
    size = std::max((hi - lo).maxCoeff(), 1e-300);
    u0 = Point(0.01, -0.02, 0.03);
    if (!opt.free_z) {
      g << 0.10, 0.03, -0.02, 0.05, -0.07, 0.04, -0.03, 0.02, 0.06;
      tg = Point(0.3, -0.2, 0.5);
    } else {
      // plane stress: eps_xz = eps_yz = 0, sigma_zz = 0, plus a rotation
      // about z; the +-z faces are traction free
      const double nu = opt.poisson, exx = 0.10, eyy = -0.07, exy = 0.04,
                   w = 0.02;
      const double ezz = -nu / (1 - nu) * (exx + eyy);
      g << exx, exy - w, 0, exy + w, eyy, 0, 0, 0, ezz;
      tg = Point(0.3, -0.2, 0);
    }
  }
  [[nodiscard]] Point xs(const Point& x) const { return (x - centre) / size; }
  [[nodiscard]] double temp(const Point& x) const {
    return 1.0 + tg.dot(xs(x));
  }
  [[nodiscard]] Point disp(const Point& x) const { return u0 + g * xs(x); }
};

struct Solved {
  Vec x;
  int iterations = 0;
};

Solved solve(const SpMat& k, const Vec& b, const VerifyOptions& opt,
             const char* what) {
  Solved r;
  if (k.rows() == 0) return r;
  const bool direct =
      opt.solver == VerifyOptions::Solver::Direct ||
      (opt.solver == VerifyOptions::Solver::Auto && k.rows() <= 20000);
  if (direct) {
    Eigen::SimplicialLDLT<SpMat> ldlt(k);
    if (ldlt.info() != Eigen::Success)
      throw BackendError(
          std::string(what) +
          ": sparse LDLT factorisation failed (singular stiffness?)");
    r.x = ldlt.solve(b);
    // one step of iterative refinement
    const Vec res = b - k * r.x;
    r.x += ldlt.solve(res);
  } else {
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(opt.cg_tolerance);
    cg.setMaxIterations(std::max<Eigen::Index>(1000, 10 * k.rows()));
    cg.compute(k);
    r.x = cg.solve(b);
    r.iterations = static_cast<int>(cg.iterations());
    if (cg.info() != Eigen::Success)
      throw BackendError(std::string(what) + ": CG did not converge (error " +
                         std::to_string(cg.error()) + ")");
  }
  return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
      .count();
}

// The patch's nodes: every node of an element once, in order of first use
// (dof: mesh node -> position in nodes, -1 when unused), and the elements'
// bases.
struct PatchNodes {
  std::vector<std::int32_t> dof;
  std::vector<NodeId> nodes;
  std::vector<ElementBasis> basis;
};

PatchNodes collect_nodes(const HexMesh& m, VerifyReport& rep) {
  PatchNodes pn;
  pn.dof.assign(m.num_node_slots(), -1);
  std::vector<std::uint8_t> slot_only(m.num_node_slots(), 0);
  for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
    const CellId c(ci);
    if (!m.is_alive(c)) continue;
    ++rep.cells;
    rep.transition_cells += m.is_transition(c);
    pn.basis.push_back(element_basis(m, c));
    rep.quadrature_points += pn.basis.back().qp.size();
    for (int i = 0; i < pn.basis.back().n; ++i) {
      const NodeId v = pn.basis.back().node[i];
      if (pn.dof[v.idx()] < 0) {
        pn.dof[v.idx()] = static_cast<std::int32_t>(pn.nodes.size());
        pn.nodes.push_back(v);
      }
      if (pn.basis.back().slot[i] >= 8) slot_only[v.idx()] = 1;
    }
  }
  rep.nodes = pn.nodes.size();
  for (NodeId v : pn.nodes) rep.hanging_nodes += slot_only[v.idx()];
  return pn;
}

// The nodes where the field is imposed: every boundary node, or with
// free_z those of the boundary faces that do not face +-z.
std::vector<std::uint8_t> fixed_nodes(const HexMesh& m, const PatchNodes& pn,
                                      const VerifyOptions& opt,
                                      VerifyReport& rep) {
  const std::vector<std::int32_t>& dof = pn.dof;
  std::vector<std::uint8_t> fixed(pn.nodes.size(), 0);
  const auto bnodes = boundary_nodes(m);
  rep.boundary_nodes = bnodes.size();
  if (!opt.free_z) {
    for (NodeId v : bnodes) fixed[dof[v.idx()]] = 1;
  } else {
    for (std::size_t ci = 0; ci < m.num_cell_slots(); ++ci) {
      const CellId c(ci);
      if (!m.is_alive(c)) continue;
      for (int f = 0; f < 6; ++f) {
        if (!m.is_boundary(half_face(c, f))) continue;
        const auto q = m.face_corners(c, f);
        const Point n = (m.point(q[2]) - m.point(q[0]))
                            .cross(m.point(q[3]) - m.point(q[1]));
        if (std::abs(n.normalized().z()) > 0.999)
          continue;  // a +-z face stays free
        for (NodeId v : q) fixed[dof[v.idx()]] = 1;
        for (int e : ref::kFaceEdge[f])
          if (NodeId v = m.slot(c, 8 + e); v.is_valid())
            fixed[dof[v.idx()]] = 1;
        if (NodeId v = m.slot(c, 20 + f); v.is_valid()) fixed[dof[v.idx()]] = 1;
      }
    }
  }
  for (auto f : fixed) rep.fixed_nodes += f;
  return fixed;
}

// One scalar (ncomp 1) or vector (3) problem: the exact field's component
// d at x, the element stiffness's share of one quadrature point, and the
// exact (constant) gradient.
struct Problem {
  int ncomp = 1;
  std::function<double(const Point&, int)> exact;
  std::function<void(const ElementBasis::Point_&, int, Eigen::MatrixXd&)>
      ke_add;
  std::function<Eigen::MatrixXd(const Point&)> exact_grad;
  const char* what = "";
};

// The stiffness of the free dofs (eq: global dof -> equation, -1 when
// fixed) and the right-hand side the fixed values ub give them.
void assemble(const PatchNodes& pn, const Problem& pb,
              const std::vector<std::int32_t>& eq, std::int32_t nfree,
              const Vec& ub, SpMat& k, Vec& rhs) {
  const int ncomp = pb.ncomp;
  const std::vector<std::int32_t>& dof = pn.dof;
  std::vector<Eigen::Triplet<double>> trip;
  rhs = Vec::Zero(nfree);
  Eigen::MatrixXd ke;
  for (const auto& b : pn.basis) {
    const int ne = b.n * ncomp;
    ke.setZero(ne, ne);
    for (const auto& q : b.qp) pb.ke_add(q, b.n, ke);
    for (int a = 0; a < ne; ++a) {
      const std::size_t ga = dof[b.node[a / ncomp].idx()] * ncomp + a % ncomp;
      const std::int32_t ra = eq[ga];
      if (ra < 0) continue;
      for (int c = 0; c < ne; ++c) {
        const std::size_t gc = dof[b.node[c / ncomp].idx()] * ncomp + c % ncomp;
        const std::int32_t rc = eq[gc];
        if (rc >= 0)
          trip.emplace_back(ra, rc, ke(a, c));
        else
          rhs[ra] -= ke(a, c) * ub[gc];
      }
    }
  }
  k.resize(nfree, nfree);
  k.setFromTriplets(trip.begin(), trip.end());
}

// The largest nodal error of u against the exact values ub.
void nodal_errors(const PatchNodes& pn, int ncomp, const Vec& u, const Vec& ub,
                  PatchResult& res) {
  const std::size_t nn = pn.nodes.size();
  for (std::size_t i = 0; i < nn; ++i) {
    double e2 = 0, v2 = 0;
    for (int d = 0; d < ncomp; ++d) {
      e2 += std::pow(u[i * ncomp + d] - ub[i * ncomp + d], 2);
      v2 += std::pow(ub[i * ncomp + d], 2);
    }
    if (std::sqrt(e2) > res.max_error) {
      res.max_error = std::sqrt(e2);
      res.worst_node = pn.nodes[i];
    }
    res.max_value = std::max(res.max_value, std::sqrt(v2));
  }
  res.rel_error =
      res.max_value > 0 ? res.max_error / res.max_value : res.max_error;
}

// The largest gradient error at the quadrature points, relative to |grad|.
void gradient_errors(const PatchNodes& pn, const Problem& pb, const Vec& u,
                     PatchResult& res) {
  const int ncomp = pb.ncomp;
  const Eigen::MatrixXd g_exact = pb.exact_grad(Point::Zero());
  const double gnorm = std::max(g_exact.norm(), 1e-300);
  for (const auto& b : pn.basis)
    for (const auto& q : b.qp) {
      Eigen::MatrixXd g = Eigen::MatrixXd::Zero(ncomp, 3);
      for (int i = 0; i < b.n; ++i)
        for (int d = 0; d < ncomp; ++d)
          for (int j = 0; j < 3; ++j)
            g(d, j) += u[pn.dof[b.node[i].idx()] * ncomp + d] * q.dndx[i][j];
      res.max_gradient_error =
          std::max(res.max_gradient_error, (g - g_exact).norm() / gnorm);
    }
}

// Imposes the exact field on the fixed nodes, solves for the others and
// measures the errors.
void run_problem(const HexMesh& m, const PatchNodes& pn,
                 const std::vector<std::uint8_t>& fixed, const Problem& pb,
                 const VerifyOptions& opt, PatchResult& res) {
  const auto t0 = std::chrono::steady_clock::now();
  const int ncomp = pb.ncomp;
  res.run = true;
  const std::size_t nn = pn.nodes.size();
  std::vector<std::int32_t> eq(nn * ncomp, -1);
  std::int32_t nfree = 0;
  for (std::size_t i = 0; i < nn; ++i)
    if (!fixed[i])
      for (int d = 0; d < ncomp; ++d) eq[i * ncomp + d] = nfree++;
  res.dofs = nn * ncomp;
  res.free_dofs = static_cast<std::size_t>(nfree);
  Vec ub(nn * ncomp);
  for (std::size_t i = 0; i < nn; ++i)
    for (int d = 0; d < ncomp; ++d)
      ub[i * ncomp + d] = pb.exact(m.point(pn.nodes[i]), d);
  Solved sol;
  {
    SpMat k;
    Vec rhs;
    assemble(pn, pb, eq, nfree, ub, k, rhs);
    sol = solve(k, rhs, opt, pb.what);
  }
  res.iterations = sol.iterations;
  Vec u = ub;
  for (std::size_t g = 0; g < eq.size(); ++g)
    if (eq[g] >= 0) u[g] = sol.x[eq[g]];
  nodal_errors(pn, ncomp, u, ub, res);
  gradient_errors(pn, pb, u, res);
  res.seconds = seconds_since(t0);
}

void heat_stiffness(const ElementBasis::Point_& q, int n, Eigen::MatrixXd& ke) {
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      ke(a, b) +=
          q.wdet * (q.dndx[a][0] * q.dndx[b][0] + q.dndx[a][1] * q.dndx[b][1] +
                    q.dndx[a][2] * q.dndx[b][2]);
}

void elasticity_stiffness(double lambda, double mu,
                          const ElementBasis::Point_& q, int n,
                          Eigen::MatrixXd& ke) {
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const auto& ga = q.dndx[a];
      const auto& gb = q.dndx[b];
      const double dot = ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          ke(3 * a + i, 3 * b + j) +=
              q.wdet * (lambda * ga[i] * gb[j] + mu * ga[j] * gb[i] +
                        (i == j ? mu * dot : 0.0));
    }
}

}  // namespace

VerifyReport verify_patch(const HexMesh& m, const VerifyOptions& opt) {
  require_adjacency(m, "verify_patch");
  if (opt.check_mesh) require_solver_mesh(m, "verify");
  VerifyReport rep;
  const Fields fld(m, opt);
  const PatchNodes pn = collect_nodes(m, rep);
  const std::vector<std::uint8_t> fixed = fixed_nodes(m, pn, opt, rep);
  if (opt.heat) {
    const Problem heat{1, [&](const Point& x, int) { return fld.temp(x); },
                       heat_stiffness,
                       [&](const Point&) {
                         return Eigen::MatrixXd(fld.tg.transpose() / fld.size);
                       },
                       "heat"};
    run_problem(m, pn, fixed, heat, opt, rep.heat);
  }
  if (opt.elasticity) {
    const double nu = opt.poisson, e = 1.0;
    const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)),
                 mu = e / (2 * (1 + nu));
    const Problem elasticity{
        3, [&](const Point& x, int d) { return fld.disp(x)[d]; },
        [lambda, mu](const ElementBasis::Point_& q, int n,
                     Eigen::MatrixXd& ke) {
          elasticity_stiffness(lambda, mu, q, n, ke);
        },
        [&](const Point&) { return Eigen::MatrixXd(fld.g / fld.size); },
        "elasticity"};
    run_problem(m, pn, fixed, elasticity, opt, rep.elasticity);
  }
  return rep;
}

std::string nothing_solved(const VerifyReport& r, const VerifyOptions& opt,
                           std::string_view free_z) {
  if (r.heat.free_dofs + r.elasticity.free_dofs != 0) return "";
  const std::string fz(free_z);
  return "every node is fixed by the imposed field, so the patch test has "
         "nothing to solve" +
         (opt.free_z
              ? " (even with " + fz +
                    ": the mesh has no node off its side faces)"
              : " (a plate one element thick? " + fz + " frees its +-z faces)");
}

}  // namespace tthex
