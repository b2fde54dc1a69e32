// tthex -- Abaqus / CalculiX .inp writer (C3D8 + *EQUATION), docs/solvers.md.
#include "core/file_io.h"
#include "hexmesh/fem/solver_io.h"

#include <cctype>
#include <cstdio>

namespace tthex {

namespace {

// CalculiX reads at most 20 characters per field: %.14g fits.
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.14g", v);
  std::string s(b);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".";
  return s;
}

void write_id_list(AtomicWriter& w, const std::vector<std::int64_t>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    w << ids[i];
    w << ((i % 16 == 15 || i + 1 == ids.size()) ? "\n" : ", ");
  }
}

}  // namespace

std::vector<std::int64_t> solver_parents(const SolverMesh& s) {
  std::vector<std::int64_t> r;
  r.reserve(s.parent.size());
  std::int64_t n = 0;
  for (std::size_t e = 0; e < s.parent.size(); ++e)
    r.push_back(e && s.parent[e] == s.parent[e - 1] ? n : ++n);
  return r;
}

std::string solver_material_name(const SolverMesh& s, int k) {
  std::string base = "MAT" + std::to_string(k);
  if (auto it = s.material_names.find(k);
      it != s.material_names.end() && !it->second.empty()) {
    std::string n;
    for (char c : it->second)
      n += std::isalnum(static_cast<unsigned char>(c))
               ? static_cast<char>(std::toupper(c))
               : '_';
    if (n.size() > 60) n.resize(60);
    base.push_back('_');
    base.append(n);
  }
  return base;
}

void write_inp(const SolverMesh& s, const std::string& path,
               const SolverWriteOptions& opt) {
  AtomicWriter w(path);
  const bool exact = opt.transition == TransitionExport::Exact;
  w << "** tthex solver export: " << s.points.size() << " nodes, "
    << s.hexes.size() << " C3D8, " << s.transition_cells
    << " transition elements written "
    << (exact
            ? "exactly (8 sub-hexes each, equations for absent lattice points)"
            : "as plain C3D8 with hanging-node equations")
    << "\n** " << s.equations.size() << " tied nodes x 3 dofs"
    << (opt.equations ? "" : " (EQUATIONS LEFT OUT: not a valid model)")
    << "\n** node sets: NALL, BOUNDARY (boundary nodes, none dependent), "
       "HANGING (dependent)\n";
  w << "*HEADING\ntthex graded hex mesh\n";
  w << "*NODE, NSET=NALL\n";
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Point& p = s.points[i];
    w << s.labels[i] << ", " << num(p.x()) << ", " << num(p.y()) << ", "
      << num(p.z()) << "\n";
  }
  std::map<int, std::vector<std::size_t>> by_mat;
  for (std::size_t e = 0; e < s.hexes.size(); ++e)
    by_mat[s.materials[e]].push_back(e);
  for (const auto& [mat, els] : by_mat) {
    w << "*ELEMENT, TYPE=C3D8, ELSET=" << solver_material_name(s, mat) << "\n";
    for (std::size_t e : els) {
      w << static_cast<long long>(e + 1);
      for (std::uint32_t v : s.hexes[e]) w << ", " << s.labels[v];
      w << "\n";
    }
  }
  if (exact) {
    // for tthex to read the deck back (a comment: solvers skip it)
    const auto par = solver_parents(s);
    w << "** TTHEX PARENTS " << par.size() << "\n";
    for (std::size_t i = 0; i < par.size(); ++i)
      w << (i % 16 ? ", " : "** ") << par[i]
        << ((i % 16 == 15 || i + 1 == par.size()) ? "\n" : "");
  }
  w << "*ELSET, ELSET=EALL\n";
  {
    std::size_t i = 0;
    for (const auto& [mat, els] : by_mat) {
      w << solver_material_name(s, mat) << (++i == by_mat.size() ? "\n" : ", ");
    }
  }
  auto nset = [&](const char* name, const std::vector<std::uint32_t>& idx) {
    if (idx.empty()) return;
    std::vector<std::int64_t> ids;
    for (std::uint32_t i : idx) ids.push_back(s.labels[i]);
    w << "*NSET, NSET=" << name << "\n";
    write_id_list(w, ids);
  };
  nset("BOUNDARY", s.boundary);
  nset("HANGING", s.hanging);
  for (const auto& [mat, els] : by_mat) {
    const std::string n = solver_material_name(s, mat);
    w << "*MATERIAL, NAME=" << n << "\n*ELASTIC\n"
      << num(opt.young) << ", " << num(opt.poisson) << "\n*DENSITY\n"
      << num(opt.density) << "\n";
    w << "*SOLID SECTION, ELSET=" << n << ", MATERIAL=" << n << "\n";
  }
  if (opt.equations && !s.equations.empty()) {
    w << "** first term = dependent dof (hanging or absent lattice node), "
         "coefficient 1\n";
    for (const auto& eq : s.equations)
      for (int d = 1; d <= 3; ++d) {
        w << "*EQUATION\n"
          << static_cast<long long>(eq.terms.size() + 1) << "\n";
        w << s.labels[eq.dependent] << ", " << d << ", 1.";
        int on_line = 1;
        for (const auto& [v, c] : eq.terms) {
          if (on_line == 4) {
            w << "\n";
            on_line = 0;
          } else {
            w << ", ";
          }
          w << s.labels[v] << ", " << d << ", " << num(-c);
          ++on_line;
        }
        w << "\n";
      }
  }
  w.commit();
}

}  // namespace tthex
