// tthex -- mesh files: .vtu (VTK XML), .msh (Gmsh 4.1; 2.2 read), .tth
// (native 8- to 26-node hexes, docs/formats.md). Format by extension,
// confirmed by content. Writers write to a temporary and rename.
#pragma once

#include "core/hex_mesh.h"
#include "core/tet_mesh.h"

#include <optional>
#include <string>
#include <vector>

namespace tthex {

//! Per-element values written as cell data (.vtu) in element order.
struct CellField {
  std::string name;
  std::vector<double> values;  //!< one per live cell, in cell-id order
};

struct WriteOptions {
  std::vector<CellField> cell_fields;
};

//! Writes a hex mesh. Live cells are numbered contiguously in id order;
//! node ids are kept where the format allows (.msh, .tth: tag = id + 1;
//! .vtu: point data "node_id"), dead nodes are dropped.
//! \throw InvalidInput for an unknown extension, IoError on write failure
void write_hex_mesh(const HexMesh& m, const std::string& path,
                    const WriteOptions& opt = {});
void write_vtu(const HexMesh& m, const std::string& path,
               const WriteOptions& opt = {});
void write_msh(const HexMesh& m, const std::string& path);
void write_tth(const HexMesh& m, const std::string& path);

//! Writes a tet mesh (.vtu or .msh), material as cell data / physical group.
void write_tet_mesh(const TetMesh& m, const std::string& path);

//! What a mesh file holds.
struct MeshFile {
  std::optional<TetMesh> tets;   //!< set when the file holds tets only
  std::optional<HexMesh> hexes;  //!< set when the file holds hexes only
};

//! Reads any supported mesh file. Elements keep file order, so cell i is the
//! i-th element of the file. \throw InvalidInput naming file, line, problem
MeshFile read_mesh(const std::string& path);
//! read_mesh(), requiring hexes / tets. \throw InvalidInput otherwise
HexMesh read_hex_mesh(const std::string& path);
TetMesh read_tet_mesh(const std::string& path);

}  // namespace tthex
