// tthex -- the patch test: proof that a graded mesh of 8- to 26-node
// transition hexes is a valid (conforming, linearly complete) finite-element
// mesh. Heat conduction and linear elasticity are assembled with the
// transition element (hexmesh/element/shape.h, sub-cell quadrature); a linear
// field is imposed on the boundary nodes; the solution must reproduce it at
// every node. Hanging nodes are degrees of freedom of the transition elements,
// so no constraint is needed.
#pragma once

#include "core/hex_mesh.h"

#include <string>
#include <string_view>

namespace tthex {

struct VerifyOptions {
  enum class Solver { Auto, Direct, ConjugateGradient };
  //! Direct = Eigen SimplicialLDLT; ConjugateGradient = Eigen CG with a
  //! diagonal preconditioner; Auto = Direct up to 20,000 free dofs, CG above
  //! (SimplicialLDLT took 207 s on 86k elasticity dofs, CG a few seconds).
  Solver solver = Solver::Auto;
  double cg_tolerance = 1e-14;  //!< relative residual for CG
  double poisson = 0.3;         //!< elasticity (E = 1)
  //! Impose the field only on boundary faces that do not face +-z, and use
  //! fields with zero flux / zero traction on +-z faces (a linear plane-
  //! stress field): the patch test for plates one element thick, where
  //! every node is on the boundary.
  bool free_z = false;
  bool heat = true, elasticity = true;
  //! Refuse meshes that fail check_solver_mesh() (false: run the patch test
  //! anyway, to see what a non-conforming mesh does to it).
  bool check_mesh = true;
};

struct PatchResult {
  bool run = false;
  std::size_t dofs = 0, free_dofs = 0;
  double max_error = 0;           //!< largest nodal |u - u_exact| (vector norm)
  double max_value = 0;           //!< largest |u_exact| at a node
  double rel_error = 0;           //!< max_error / max_value
  double max_gradient_error = 0;  //!< largest |grad u - exact| at a
                                  //!< quadrature point, relative to |grad|
  NodeId worst_node;              //!< where max_error is
  int iterations = 0;             //!< CG only
  double seconds = 0;
};

struct VerifyReport {
  std::size_t cells = 0, transition_cells = 0, nodes = 0;
  std::size_t boundary_nodes = 0, fixed_nodes = 0, hanging_nodes = 0;
  std::size_t quadrature_points = 0;
  PatchResult heat, elasticity;
  [[nodiscard]] double worst() const {
    return std::max(heat.rel_error, elasticity.rel_error);
  }
};

//! Runs the patch tests.
//! \throw TopologyError when check_solver_mesh() fails (inverted elements,
//! broken grading), BackendError when the solver fails, InvalidInput
//! without adjacency (require_adjacency())
VerifyReport verify_patch(const HexMesh& m, const VerifyOptions& opt = {});

//! Every node fixed by the imposed field (a plate one element thick: all
//! its nodes are on the boundary) leaves nothing to solve: that is no pass
//! and no failure of the elements, but a test that could not run. Returns
//! the refusal for that case ("" when something was solved); free_z names
//! VerifyOptions::free_z as the caller spells it ("--free-z").
std::string nothing_solved(const VerifyReport& r, const VerifyOptions& opt,
                           std::string_view free_z);

}  // namespace tthex
