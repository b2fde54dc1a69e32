// tthex -- tet-mesh reader dispatch by extension, and TetFile -> TetMesh.
#include "core/file_io.h"
#include "tetmesh/read_text_detail.h"

#include <filesystem>

namespace tthex {

TetMesh to_tet_mesh(const TetFile& f) {
  TetMesh m;
  m.reserve(f.points.size(), f.tets.size());
  for (const Point& p : f.points) m.add_node(p);
  for (std::size_t t = 0; t < f.tets.size(); ++t) {
    const auto& q = f.tets[t];
    m.add_tet({NodeId(q[0]), NodeId(q[1]), NodeId(q[2]), NodeId(q[3])},
              f.materials[t]);
  }
  m.material_names() = f.material_names;
  return m;
}

bool is_tet_file_extension(const std::string& ext) {
  return ext == ".node" || ext == ".ele" || ext == ".unv" || ext == ".inp" ||
         ext == ".cdb" || ext == ".ans" || ext == ".mesh" || ext == ".vtk" ||
         ext == ".k" || ext == ".key";
}

namespace {

std::string with_extension(const std::string& path, const char* ext) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + ext;
  return path.substr(0, dot) + ext;
}

}  // namespace

TetFile read_tet_file(const std::string& path) {
  const std::string ext = extension(path);
  if (ext == ".node" || ext == ".ele") {
    const std::string node = with_extension(path, ".node");
    const std::string ele = with_extension(path, ".ele");
    const std::string node_text = read_file(node);
    const std::string ele_text = read_file(ele);
    TetFile f = read_tetgen(node, node_text, ele, ele_text);
    const std::string face = with_extension(path, ".face");
    std::error_code ec;
    if (std::filesystem::is_regular_file(face, ec)) {
      const std::size_t n = check_tetgen_faces(f, face, read_file(face));
      (void)n;
    }
    return f;
  }
  if (!is_tet_file_extension(ext))
    throw InvalidInput(path + ": unknown tet mesh format '" + ext + "'");
  const std::string text = read_file(path);
  if (text.empty()) throw InvalidInput(path + ": line 1: empty file");
  if (ext == ".unv") return read_unv(path, text);
  if (ext == ".inp") return read_inp(path, text);
  if (ext == ".cdb") return read_cdb(path, text);
  if (ext == ".ans") return read_ans(path, text);
  if (ext == ".mesh") return read_medit(path, text);
  if (ext == ".k" || ext == ".key") return read_k(path, text);
  return read_vtk_legacy(path, text);
}

}  // namespace tthex
