// tthex -- LS-DYNA keyword .k writer (docs/solvers.md): *NODE, *PART,
// *SECTION_SOLID, *MAT_ELASTIC, *ELEMENT_SOLID, *SET_NODE_LIST, and one
// *CONSTRAINED_LINEAR_GLOBAL per tied dof with the dependent node first.
#include "core/error.h"
#include "core/file_io.h"
#include "hexmesh/fem/solver_io.h"

#include <cstdio>

namespace tthex {

namespace {

std::string fixed(const char* fmt, double v) {
  char b[40];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::string i8(long long v) {
  char b[24];
  std::snprintf(b, sizeof b, "%8lld", v);
  return b;
}

std::string i10(long long v) {
  char b[24];
  std::snprintf(b, sizeof b, "%10lld", v);
  return b;
}

}  // namespace

void write_k(const SolverMesh& s, const std::string& path,
             const SolverWriteOptions& opt) {
  // fixed columns: *NODE = I8, 3E16, I8, I8; *ELEMENT_SOLID = 10 x I8 (ids
  // above 99,999,999 would need the long format)
  TTHEX_CHECK(s.labels.empty() || s.labels.back() < 100000000,
              "LS-DYNA .k: node ids too large");
  AtomicWriter w(path);
  const bool exact = opt.transition == TransitionExport::Exact;
  w << "*KEYWORD\n*TITLE\ntthex graded hex mesh\n";
  w << "$ tthex solver export: " << s.points.size() << " nodes, "
    << s.hexes.size() << " hexes, " << s.transition_cells
    << " transition elements written "
    << (exact ? "exactly (8 sub-hexes each)"
              : "as plain hexes with hanging-node constraints")
    << "\n$ node sets: 1 = BOUNDARY (no dependent node), 2 = HANGING "
       "(dependent nodes)\n";
  w << "*NODE\n$#   nid               x               y               z      "
       "tc      rc\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    w << i8(s.labels[i]);
    for (int d = 0; d < 3; ++d) w << fixed("%16.8e", s.points[i][d]);
    w << "       0       0\n";
  }
  std::map<int, int> part;  // material -> part id
  for (int m : s.materials) part.emplace(m, 0);
  int pid = 0;
  for (auto& [m, p] : part) p = ++pid;
  for (const auto& [m, p] : part) {
    w << "*PART\n"
      << solver_material_name(s, m) << "\n$#     pid     secid       mid\n"
      << i10(p) << i10(p) << i10(p) << "\n";
    w << "*SECTION_SOLID\n$#   secid    elform\n" << i10(p) << i10(2) << "\n";
    w << "*MAT_ELASTIC\n$#     mid        ro         e        pr\n"
      << i10(p) << fixed("%10.3e", opt.density) << fixed("%10.4g", opt.young)
      << fixed("%10.4g", opt.poisson) << "\n";
  }
  w << "*ELEMENT_SOLID\n$#   eid     pid      n1      n2      n3      n4      "
       "n5      n6      n7      n8\n";
  for (std::size_t e = 0; e < s.hexes.size(); ++e) {
    w << i8(static_cast<long long>(e + 1)) << i8(part.at(s.materials[e]));
    for (std::uint32_t v : s.hexes[e]) w << i8(s.labels[v]);
    w << "\n";
  }
  if (exact) {
    // for tthex to read the deck back (a comment: LS-DYNA skips it)
    const auto par = solver_parents(s);
    w << "$ TTHEX PARENTS " << par.size() << "\n";
    for (std::size_t i = 0; i < par.size(); ++i)
      w << (i % 16 ? ", " : "$ ") << par[i]
        << ((i % 16 == 15 || i + 1 == par.size()) ? "\n" : "");
  }
  auto nset = [&](int sid, const std::vector<std::uint32_t>& idx) {
    if (idx.empty()) return;
    w << "*SET_NODE_LIST\n$#     sid\n" << i10(sid) << "\n";
    for (std::size_t i = 0; i < idx.size(); ++i)
      w << i10(s.labels[idx[i]])
        << ((i % 8 == 7 || i + 1 == idx.size()) ? "\n" : "");
  };
  nset(1, s.boundary);
  nset(2, s.hanging);
  if (opt.equations && !s.equations.empty()) {
    w << "$ u_dep - sum w_i u_i = 0 per dof; the FIRST node (coefficient 1.0) "
         "is the\n"
         "$ dependent one (hanging node or absent lattice point), the others "
         "are free.\n";
    long long lcid = 0;
    for (const auto& eq : s.equations)
      for (int d = 1; d <= 3; ++d) {
        w << "*CONSTRAINED_LINEAR_GLOBAL\n" << i10(++lcid) << "\n";
        // free format (commas) keeps every digit of the weights
        w << s.labels[eq.dependent] << ", " << d << ", 1.0\n";
        for (const auto& [v, c] : eq.terms)
          w << s.labels[v] << ", " << d << ", " << fixed("%.14g", -c) << "\n";
      }
  }
  w << "*END\n";
  w.commit();
}

}  // namespace tthex
