// tthex -- readers of tetrahedral meshes written by other tools: TetGen
// .node/.ele(/.face), I-DEAS universal .unv, Abaqus/CalculiX .inp, ANSYS .cdb
// (NBLOCK/EBLOCK) and the PREP7 command form .ans, Medit .mesh and VTK legacy
// .vtk, and the solver decks tthex export writes (.inp hexes with *EQUATION,
// LS-DYNA .k). (Gmsh .msh and .vtu are read by hexmesh/io/mesh_io.h, which also
// dispatches to these readers by extension.)
//
// Every reader keeps the file's element order and node ids, carries
// materials, and refuses malformed input with InvalidInput
// "<file>: line N: <problem>": truncated sections, wrong counts, negative or
// duplicate ids, non-numeric or non-finite numbers, elements naming missing
// nodes. Quadratic tets (10 nodes) are read as their 4 corners, with a
// warning. Elements of other kinds are counted and skipped.
#pragma once

#include "core/tet_mesh.h"

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tthex {

//! What a tet reader found, in file order.
struct TetFile {
  std::string format;                     //!< "tetgen", "unv", "inp", ...
  std::vector<Point> points;              //!< in file order
  std::vector<std::int64_t> node_ids;     //!< the file's id of each point
  std::vector<std::uint32_t> node_lines;  //!< line of each point
  std::vector<std::array<std::uint32_t, 4>> tets;  //!< indices into points
  std::vector<std::int64_t> tet_ids;     //!< the file's id of each tet
  std::vector<int> materials;            //!< one per tet
  std::vector<std::uint32_t> tet_lines;  //!< line of each tet
  std::map<int, std::string> material_names;
  std::size_t quadratic_tets = 0;    //!< 10-node tets read as corners
  std::size_t skipped_elements = 0;  //!< elements of other kinds
  std::vector<std::string> warnings;

  // Solver decks (.inp, .k) hold hexes too; a tet mesh does not use them
  // (they are counted in skipped_elements as well), hexmesh/mesh_io.h does.
  //! Linear hexes (corners in DESIGN.md order, indices into points).
  std::vector<std::array<std::uint32_t, 8>> hexes;
  std::vector<std::int64_t> hex_ids;     //!< the file's id of each hex
  std::vector<int> hex_materials;        //!< one per hex
  std::vector<std::uint32_t> hex_lines;  //!< line of each hex
  std::size_t quadratic_hexes = 0;       //!< 20/27-node hexes read as corners
  //! One linear constraint of one dof (*EQUATION, *CONSTRAINED_LINEAR_GLOBAL):
  //! sum coef_i u_i = 0 over (point index, coef) terms, in file order.
  struct Equation {
    int dof = 0;
    std::vector<std::pair<std::uint32_t, double>> terms;
    std::uint32_t line = 0;
  };
  std::vector<Equation> equations;
  //! tthex's exact export names the element each hex came from in a comment
  //! table ("TTHEX PARENTS", docs/solvers.md): one 1-based id per hex, in
  //! element order. Empty when the file has none.
  std::vector<std::int64_t> hex_parents;
  std::uint32_t parents_line = 0;
};

//! The TetMesh of a TetFile: node i = point i, tet i = element i.
TetMesh to_tet_mesh(const TetFile& f);

//! True when ext (".ele", ...) is read by read_tet_file().
bool is_tet_file_extension(const std::string& ext);

//! Reads a file by extension: .node/.ele (TetGen; the other file of the pair
//! is found next to it, a .face is checked when present), .unv, .inp, .cdb,
//! .ans, .mesh, .vtk. \throw InvalidInput naming file, line, problem;
//! IoError when a file cannot be read
TetFile read_tet_file(const std::string& path);

// Per-format readers of a whole-file buffer; path names the file in errors.
TetFile read_tetgen(const std::string& node_path, std::string_view node_text,
                    const std::string& ele_path, std::string_view ele_text);
//! Checks a TetGen .face file against f (node ids exist); counts its faces.
std::size_t check_tetgen_faces(const TetFile& f, const std::string& path,
                               std::string_view text);
TetFile read_unv(const std::string& path, std::string_view text);
TetFile read_inp(const std::string& path, std::string_view text);
TetFile read_cdb(const std::string& path, std::string_view text);
TetFile read_ans(const std::string& path, std::string_view text);
TetFile read_medit(const std::string& path, std::string_view text);
TetFile read_vtk_legacy(const std::string& path, std::string_view text);
//! LS-DYNA keyword file (.k, .key): *NODE, *ELEMENT_SOLID (hexes; tets as
//! 8 nodes with n4 repeated), *PART, *CONSTRAINED_LINEAR_GLOBAL.
TetFile read_k(const std::string& path, std::string_view text);

}  // namespace tthex
