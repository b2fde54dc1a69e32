// libFuzzer target for one tet-mesh reader, chosen at compile time by
// TTHEX_FUZZ_FORMAT (inp, unv, cdb, ans, medit, vtk, tetgen, msh): the input
// must parse or throw tthex::Error; anything else (crash, sanitizer report,
// other exception, leak) is a finding.
#include "core/error.h"
#include "hexmesh/io/mesh_io.h"
#include "tetmesh/tet_io.h"
#include "tetmesh/validate.h"

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#define TTHEX_STR2(x) #x
#define TTHEX_STR(x) TTHEX_STR2(x)

namespace {

// Reads the input as the selected format; returns the tets found.
tthex::TetFile read(std::string_view text) {
  const std::string fmt = TTHEX_STR(TTHEX_FUZZ_FORMAT);
  const std::string name = "fuzz." + fmt;
  if (fmt == "inp") return tthex::read_inp(name, text);
  if (fmt == "unv") return tthex::read_unv(name, text);
  if (fmt == "cdb") return tthex::read_cdb(name, text);
  if (fmt == "ans") return tthex::read_ans(name, text);
  if (fmt == "medit") return tthex::read_medit(name, text);
  if (fmt == "vtk") return tthex::read_vtk_legacy(name, text);
  if (fmt == "tetgen") {  // .node and .ele split at the first NUL byte
    const std::size_t z = text.find('\0');
    const std::string_view node = text.substr(0, z);
    const std::string_view ele =
        z == std::string_view::npos ? std::string_view() : text.substr(z + 1);
    tthex::TetFile f = tthex::read_tetgen("f.node", node, "f.ele", ele);
    return f;
  }
  // msh goes through the file dispatch (ASCII and binary)
  static const std::string path =
      "/tmp/tthex_fuzz_" + std::to_string(::getpid()) + ".msh";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  return tthex::read_tet_contents(path);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tthex::TetFile f = read(text);
    const tthex::TetMesh m = tthex::to_tet_mesh(f);
    (void)tthex::check_tet_mesh(m);
    tthex::TetMesh r = m;
    try {
      tthex::repair_tet_mesh(r);
    } catch (const tthex::TopologyError&) {
    }
  } catch (const tthex::Error&) {
  }
  return 0;
}
