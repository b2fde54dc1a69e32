// tthex -- Exodus II .exo writer (Debian libexodusii-dev, built with
// TTHEX_HAVE_EXODUS): one HEX8 block per material, node and element number
// maps with the labels of the other writers, node sets 1 = BOUNDARY and
// 2 = HANGING. Exodus has no constraint equations (docs/solvers.md).
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/fem/solver_io.h"

#include <unistd.h>
#include <cstdio>

#if defined(TTHEX_HAVE_EXODUS)
#include <exodusII.h>
#endif

namespace tthex {

#if defined(TTHEX_HAVE_EXODUS)

void write_exo(const SolverMesh& s, const std::string& path) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  int cpu_ws = 8, io_ws = 8;
  const int id = ex_create(tmp.c_str(), EX_CLOBBER, &cpu_ws, &io_ws);
  if (id < 0) throw IoError(path + ": cannot create Exodus file");
  auto check = [&](int rc, const char* what) {
    if (rc < 0) {
      ex_close(id);
      std::remove(tmp.c_str());
      throw IoError(path + ": Exodus " + what + " failed");
    }
  };
  std::map<int, std::vector<std::size_t>> by_mat;
  for (std::size_t e = 0; e < s.hexes.size(); ++e)
    by_mat[s.materials[e]].push_back(e);
  const int nsets = (s.boundary.empty() ? 0 : 1) + (s.hanging.empty() ? 0 : 1);
  check(ex_put_init(id, "tthex graded hex mesh", 3,
                    static_cast<int64_t>(s.points.size()),
                    static_cast<int64_t>(s.hexes.size()),
                    static_cast<int64_t>(by_mat.size()), nsets, 0),
        "init");
  std::vector<double> x(s.points.size()), y(x.size()), z(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = s.points[i].x();
    y[i] = s.points[i].y();
    z[i] = s.points[i].z();
  }
  check(ex_put_coord(id, x.data(), y.data(), z.data()), "coordinates");
  std::vector<int> nmap(s.labels.begin(), s.labels.end());
  check(ex_put_node_num_map(id, nmap.data()), "node map");
  std::vector<int> emap;
  int bid = 0;
  for (const auto& [mat, els] : by_mat) {
    ++bid;
    check(ex_put_elem_block(id, bid, "HEX8", static_cast<int64_t>(els.size()),
                            8, 0),
          "block");
    std::vector<int> conn;
    for (std::size_t e : els) {
      for (std::uint32_t v : s.hexes[e])
        conn.push_back(static_cast<int>(v + 1));
      emap.push_back(static_cast<int>(e + 1));
    }
    check(ex_put_elem_conn(id, bid, conn.data()), "connectivity");
    const std::string name = solver_material_name(s, mat);
    check(ex_put_name(id, EX_ELEM_BLOCK, bid, name.c_str()), "block name");
  }
  check(ex_put_elem_num_map(id, emap.data()), "element map");
  auto nset = [&](int sid, const std::vector<std::uint32_t>& idx,
                  const char* name) {
    if (idx.empty()) return;
    std::vector<int> l;
    for (std::uint32_t i : idx) l.push_back(static_cast<int>(i + 1));
    check(ex_put_node_set_param(id, sid, static_cast<int64_t>(l.size()), 0),
          "node set");
    check(ex_put_node_set(id, sid, l.data()), "node set");
    check(ex_put_name(id, EX_NODE_SET, sid, name), "node set name");
  };
  nset(1, s.boundary, "BOUNDARY");
  nset(2, s.hanging, "HANGING");
  check(ex_close(id), "close");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot rename the temporary file");
  }
}

#else

void write_exo(const SolverMesh&, const std::string& path) {
  throw BackendError(
      path +
      ": this tthex was built without Exodus II (Debian libexodusii-dev; "
      "configure with TTHEX_HAVE_EXODUS)");
}

#endif

}  // namespace tthex
