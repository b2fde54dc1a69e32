// tthex -- mesh files: .vtu (VTK XML), .msh (Gmsh 4.1; 2.2 read, ASCII and
// binary), .tth (native 8- to 26-node hexes, docs/formats.md), and the tet
// formats of tetmesh/tet_io.h (.node/.ele, .unv, .inp, .cdb, .ans, .mesh,
// .vtk; read only). Format by extension, confirmed by content. Writers write
// to a temporary and rename.
#pragma once

#include "core/cell_field.h"
#include "core/hex_mesh.h"
#include "core/tet_mesh.h"
#include "tetmesh/tet_io.h"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tthex {

struct WriteOptions {
  std::vector<CellField> cell_fields = {};
  //! Write the corners of transition elements only (the file then holds a
  //! non-conforming mesh: tthex info says so when it reads it back).
  bool drop_transitions = false;
  //! .vtu: ASCII arrays instead of the default binary ones (appended, zlib
  //! blocks, as ParaView writes); for reading the file by eye or diffing it.
  bool vtu_ascii = false;
};

//! Writes a hex mesh. .tth keeps all 26 slots; .vtu and .msh write the 8
//! corners of each hex as a linear hex and carry the transition elements'
//! slots beside (.vtu: cell data "tthex_slots"; .msh: 3-node lines and
//! 9-node quads in the physical groups "tthex:midedge" / "tthex:midface";
//! docs/formats.md), which their readers put back. Live cells are numbered
//! contiguously in id order; node ids are kept as the file's 1-based ids
//! (.msh, .tth: tag = id + 1; .vtu: point data "node_id" = id + 1), dead
//! nodes are dropped.
//! \throw InvalidInput for an unknown extension, for a graded mesh whose
//! slots .msh cannot express (unless opt.drop_transitions), IoError on write
//! failure
void write_hex_mesh(const HexMesh& m, const std::string& path,
                    const WriteOptions& opt = {});
void write_vtu(const HexMesh& m, const std::string& path,
               const WriteOptions& opt = {});
void write_msh(const HexMesh& m, const std::string& path,
               const WriteOptions& opt = {});
void write_tth(const HexMesh& m, const std::string& path);

//! Writes a tet mesh (.vtu or .msh), material as cell data / physical group.
void write_tet_mesh(const TetMesh& m, const std::string& path,
                    bool vtu_ascii = false);

//! What a mesh file holds.
struct MeshFile {
  std::optional<TetMesh> tets;        //!< set when the file holds tets only
  std::optional<HexMesh> hexes;       //!< set when the file holds hexes only
  std::vector<std::string> warnings;  //!< e.g. quadratic tets read as corners
};

//! Everything a reader found in a file, before it becomes a TetMesh or a
//! HexMesh: points in file order and elements (as indices into `points`) in
//! file order, tets and hexes apart. read_mesh() builds its result from this;
//! use it directly to look at files that mix element kinds.
struct MeshContents {
  std::vector<Point> points;
  //! The node id each point asks for (.msh/.tth: tag - 1; .vtu: point data
  //! "node_id" - 1), or empty when the file names none.
  std::vector<std::int64_t> node_ids;
  std::vector<std::array<std::uint32_t, 8>> hexes;  //!< corners, DESIGN order
  std::vector<int> hex_materials;
  //! Optional slots 8-25 of transition hexes (.tth, .vtu, .msh): hex index
  //! and the 18 point indices, kNoPoint where a slot is empty.
  std::vector<std::pair<std::uint32_t, std::array<std::uint32_t, 18>>> extra;
  std::vector<std::array<std::uint32_t, 4>> tets;
  std::vector<int> tet_materials;
  std::map<int, std::string> material_names;
  //! Elements of other kinds (points, lines, triangles, quads, ...) skipped.
  std::size_t skipped_elements = 0;
  std::vector<std::string> warnings;  //!< what the reader changed or dropped
  static constexpr std::uint32_t kNoPoint = 0xffffffffu;
};

//! The hex mesh of contents built in memory (arrays from a script, the
//! Python module's HexMesh(points, hexes)), checked as a reader checks a
//! file: finite coordinates, every corner and slot naming an existing
//! point, one material per hex (or none: all 0), node_ids (when given: one
//! per point, none negative or repeated) kept as the nodes' ids as
//! read_mesh() keeps a file's, and slot rows as the readers take them
//! (check_slot_row: no corner in a slot, no node in two). Numbers in the
//! messages are 0-based positions in the arrays. Tets, if any, are refused.
//! \throw InvalidInput "<what>: <problem>"
HexMesh make_hex_mesh(const MeshContents& c, const std::string& what);
//! The tet mesh of contents built in memory, checked likewise (finite
//! coordinates, corners naming points, one material per tet or none).
//! \throw InvalidInput "<what>: <problem>"
TetMesh make_tet_mesh(MeshContents c, const std::string& what);

//! Reads a file's contents without requiring one element kind.
//! \throw InvalidInput naming file, line, problem; IoError if unreadable
MeshContents read_mesh_contents(const std::string& path);

//! Reads any supported mesh file. Elements keep file order, so cell i is the
//! i-th element of the file. Hex meshes keep the file's node ids (missing
//! ids become dead nodes) when the largest id is below 8 * nodes + 2^20;
//! otherwise (.msh/.vtu only) nodes are renumbered in file order. Tet meshes
//! are numbered in file order. Other element kinds are skipped. \throw
//! InvalidInput naming file, line, problem
MeshFile read_mesh(const std::string& path);
//! read_mesh(), requiring hexes / tets. \throw InvalidInput otherwise
HexMesh read_hex_mesh(const std::string& path);
TetMesh read_tet_mesh(const std::string& path);

//! A tet mesh file of any supported format with what the reader kept beside
//! the mesh (file node and element ids, source lines, warnings); see
//! tetmesh/tet_io.h. The ids are the file's (docs/formats.md, "Numbering"):
//! .msh node tags, .vtu point data "node_id", else the position counted from
//! 1; element ids are positions counted from 1 for .msh/.vtu. \throw
//! InvalidInput as read_mesh, and when the file holds hexes or no tets
TetFile read_tet_contents(const std::string& path);

}  // namespace tthex
