// tthex -- solver-ready output of graded hex meshes: Abaqus/CalculiX .inp,
// LS-DYNA .k, Exodus II .exo, Medit .mesh (docs/solvers.md), and the checks
// every writer makes first.
//
// No solver format has the 8- to 26-node transition hex. Two exports:
//  - Constraints: every hex is a plain 8-node hex on its corners; every
//    hanging node (a node in an optional slot that is a corner of a finer
//    neighbour) is tied to its parent edge (u_m = (u_a + u_b)/2) or face
//    (u_f = mean of the 4 corners). Chains (a parent corner that hangs on a
//    coarser element) are resolved, so every equation's other terms are free
//    nodes. This is the conventional hanging-node model (the transition
//    element with every surplus forced to 0).
//  - Exact: every transition hex becomes the 8 trilinear hexes of its 3x3x3
//    lattice; lattice points with no node get a new node tied to the
//    element's own interpolation. Equal to the transition element
//    (transition-element.md, check 8).
// In both, the first term of an equation is the dependent one, with
// coefficient 1, and no dependent node is in the boundary node set.
#pragma once

#include "core/hex_mesh.h"

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tthex {

//! What check_solver_mesh() found: one message per problem (the first 50)
//! and the cells involved (1-based ids in the messages, as written).
struct SolverMeshCheck {
  std::vector<std::string> problems;
  std::size_t inverted = 0, illegal_slots = 0, broken_grading = 0;
  [[nodiscard]] bool ok() const {
    return inverted + illegal_slots + broken_grading == 0;
  }
};

//! Checks what a solver needs: no inverted element (det J <= 0 at the
//! centroid or a Gauss point of any octant), legal slot masks (a midface
//! node needs its face's 4 midedge nodes), and 2:1 grading that conforms:
//! every hex on an edge agrees on its midedge node, the two hexes on a face
//! agree on its midface node, a graded face meets 2 or 4 finer faces whose
//! corners are the coarse face's corners and slot nodes. With
//! `element_traces` (the transition element's view: verify, exact export)
//! also: the coarse element's trace on a graded face equals the finer
//! faces' traces (no midedge node parallel to a 2:1 split without the
//! matching midface node, say). The constraints export does not need that:
//! its coarse hexes are trilinear and the hanging nodes are tied to them.
//! \throw InvalidInput without adjacency (require_adjacency())
SolverMeshCheck check_solver_mesh(const HexMesh& m, bool element_traces = true);
//! \throw TopologyError naming the elements when check_solver_mesh() fails
void require_solver_mesh(const HexMesh& m, const std::string& what,
                         bool element_traces = true);

//! Nodes on the boundary: corners and slot nodes of boundary half-faces.
//! \throw InvalidInput without adjacency (require_adjacency())
std::vector<NodeId> boundary_nodes(const HexMesh& m);

enum class TransitionExport { Constraints, Exact };

//! A homogeneous linear equation over the 3 displacement dofs (one per dof
//! direction in the files): u_dep - sum w_i u_i = 0.
struct NodeEquation {
  std::uint32_t dependent;  //!< index into SolverMesh::points
  std::vector<std::pair<std::uint32_t, double>> terms;  //!< independents, w_i
};

//! A mesh of plain 8-node hexes plus equations: what every writer writes.
struct SolverMesh {
  std::vector<Point> points;
  std::vector<std::int64_t> labels;  //!< node label (id + 1; new nodes after)
  std::vector<std::array<std::uint32_t, 8>> hexes;  //!< corners, DESIGN order
  std::vector<int> materials;                       //!< per hex
  std::vector<std::int64_t> parent;                 //!< source cell id + 1
  std::vector<NodeEquation> equations;
  std::vector<std::uint32_t> boundary;  //!< boundary nodes, none dependent
  std::vector<std::uint32_t> hanging;   //!< dependent nodes
  std::map<int, std::string> material_names;
  std::size_t transition_cells = 0;
};

//! \throw TopologyError when check_solver_mesh fails, InvalidInput without
//! adjacency (require_adjacency()) and, for Constraints, when a hanging node
//! lies off its parents' midpoint (beyond 1e-9 of their spread: tied there,
//! the equations would not reproduce a linear field; Exact models it)
SolverMesh make_solver_mesh(const HexMesh& m, TransitionExport mode);

struct SolverWriteOptions {
  TransitionExport transition = TransitionExport::Constraints;
  //! Write the hanging-node equations (false only for the tests that show a
  //! deck without them fails the patch test).
  bool equations = true;
  double young = 210000.0;  //!< written for every material
  double poisson = 0.3;
  double density = 7.85e-9;
};

//! Writes a solver mesh by extension: .inp, .k (.key), .exo (.e), .mesh.
//! Atomic (temporary + rename).
//! \throw TopologyError for a mesh check failure, InvalidInput for an
//! unknown extension or a mesh without adjacency (require_adjacency()),
//! IoError on write failure
void write_solver_mesh(const HexMesh& m, const std::string& path,
                       const SolverWriteOptions& opt = {});
bool is_solver_extension(const std::string& ext);

//! MAT<id>[_NAME]: the material's name as .inp/.k/.exo write it.
std::string solver_material_name(const SolverMesh& s, int material);
//! The source element of each solver hex, numbered 1..n over the source's
//! live cells (SolverMesh::parent made contiguous): the "TTHEX PARENTS"
//! comment table of an exact export, which lets tthex read the deck back.
std::vector<std::int64_t> solver_parents(const SolverMesh& s);

void write_inp(const SolverMesh& s, const std::string& path,
               const SolverWriteOptions& opt);
void write_k(const SolverMesh& s, const std::string& path,
             const SolverWriteOptions& opt);
void write_medit(const SolverMesh& s, const std::string& path);
//! \throw BackendError when tthex was built without Exodus II
void write_exo(const SolverMesh& s, const std::string& path);

}  // namespace tthex
