// tthex -- reading back the solver decks of tthex export (.inp, .k): the
// graded mesh is rebuilt from the plain hexes and their ties, and the deck
// is checked to be exactly what tthex export writes for that mesh
// (docs/solvers.md, "Reading decks back").
//  - constraints: every hex is a graded-mesh hex; a tied (dependent) node
//    that shares a hex edge with both ends of an edge of a hex is that
//    hex's midedge node, one that shares an edge with the 4 midedge nodes
//    of a face its midface node;
//  - exact: the "TTHEX PARENTS" table groups the 8 sub-hexes of every
//    transition element; the lattice points that are nodes (not tied) fill
//    its slots, the tied ones are dropped.
#include "core/reference_hex.h"
#include "hexmesh/element/transition.h"
#include "hexmesh/fem/solver_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace tthex::io {

namespace {

using Terms = std::map<std::uint32_t, double>;  // point -> weight

struct Tie {
  Terms terms;
  unsigned dofs = 0;  // bit d-1 for dof d
  std::uint32_t line = 0;
};

class DeckReader {
 public:
  DeckReader(MeshContents& c, const TetFile& f, const std::string& path)
      : c_(c), f_(f), path_(path) {}

  void run() {
    labels_ = c_.node_ids;
    ties();
    if (ties_.empty() && f_.hex_parents.empty()) return;  // a plain hex deck
    const MeshContents deck = c_;
    const bool exact = !f_.hex_parents.empty();
    exact ? rebuild_exact() : rebuild_constraints();
    verify(deck,
           exact ? TransitionExport::Exact : TransitionExport::Constraints);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InvalidInput(
        path_ + (line ? ": line " + std::to_string(line) : std::string()) +
        ": " + what);
  }
  // a deck point by the file's label
  std::string label(std::uint32_t p) const {
    return "node " + std::to_string(labels_[p] + 1);
  }

  // The equations as ties u_dep = sum w_i u_i, one per dependent node, the
  // same in dofs 1-3.
  void ties() {
    for (const TetFile::Equation& e : f_.equations) {
      if (e.dof < 1 || e.dof > 3)
        fail(e.line, e.dof ? "a tie of dof " + std::to_string(e.dof) +
                                 " (tthex reads decks that tie dofs 1-3 alike)"
                           : "an equation over several dofs (tthex reads ties "
                             "of one dof)");
      const auto [dep, c0] = e.terms.front();
      if (c0 == 0)
        fail(e.line, "the first term (the dependent node) has coefficient 0");
      Terms t;
      for (std::size_t i = 1; i < e.terms.size(); ++i) {
        if (e.terms[i].first == dep)
          fail(e.line, label(dep) + " is tied to itself");
        t[e.terms[i].first] += -e.terms[i].second / c0;
      }
      auto [it, fresh] = ties_.try_emplace(dep, Tie{t, 0, e.line});
      Tie& tie = it->second;
      if (tie.dofs & (1u << (e.dof - 1)))
        fail(e.line,
             label(dep) + " is tied twice in dof " + std::to_string(e.dof));
      if (!fresh && !same(tie.terms, t))
        fail(e.line, label(dep) + ": its ties differ between dofs");
      tie.dofs |= 1u << (e.dof - 1);
    }
    for (const auto& [p, tie] : ties_)
      if (tie.dofs != 7u)
        fail(tie.line, label(p) + " is not tied in all of dofs 1, 2 and 3");
  }

  static bool same(const Terms& a, const Terms& b) {
    if (a.size() != b.size()) return false;
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j)
      if (i->first != j->first || std::abs(i->second - j->second) >
                                      1e-9 * std::max(1.0, std::abs(i->second)))
        return false;
    return true;
  }

  bool tied(std::uint32_t p) const { return ties_.count(p) != 0; }

  // True when o's tie is the mean of the points pts (each in free nodes):
  // what tthex export writes for the midedge node of the edge pts (or the
  // midface node of the face pts). A tied corner of a coarser hex is a
  // common edge neighbour of a finer edge's ends too; this tells them apart.
  bool is_mean_of(std::uint32_t o,
                  std::initializer_list<std::uint32_t> pts) const {
    Terms mean;
    const double w = 1.0 / static_cast<double>(pts.size());
    for (std::uint32_t p : pts) {
      auto it = ties_.find(p);
      if (it == ties_.end()) {
        mean[p] += w;
        continue;
      }
      for (const auto& [q, x] : it->second.terms) mean[q] += w * x;
    }
    for (auto i = mean.begin(); i != mean.end();)
      i = std::abs(i->second) < 1e-15 ? mean.erase(i) : std::next(i);
    return same(ties_.at(o).terms, mean);
  }

  void rebuild_exact() {
    const auto& par = f_.hex_parents;
    const std::size_t pl = f_.parents_line;
    if (par.size() != c_.hexes.size())
      fail(pl, "TTHEX PARENTS lists " + std::to_string(par.size()) +
                   " elements, the deck has " +
                   std::to_string(c_.hexes.size()) + " hexes");
    std::vector<std::array<std::uint32_t, 8>> hexes;
    std::vector<int> mats;
    std::vector<std::pair<std::uint32_t, std::array<std::uint32_t, 18>>> extra;
    std::vector<std::uint8_t> corner(c_.points.size(), 0);
    for (std::size_t i = 0; i < par.size();) {
      std::size_t n = 1;
      while (i + n < par.size() && par[i + n] == par[i]) ++n;
      const std::string which = "element " + std::to_string(i + 1);
      if (par[i] != static_cast<std::int64_t>(hexes.size()) + 1)
        fail(pl, "TTHEX PARENTS: " + which + " names parent " +
                     std::to_string(par[i]) + ", " +
                     std::to_string(hexes.size() + 1) +
                     " expected (1, 2, ... in element order)");
      if (n != 1 && n != 8)
        fail(pl, "TTHEX PARENTS: parent " + std::to_string(par[i]) + " has " +
                     std::to_string(n) +
                     " elements (1, or the 8 of a transition element)");
      for (std::size_t k = 1; k < n; ++k)
        if (c_.hex_materials[i + k] != c_.hex_materials[i])
          fail(pl, "the 8 elements of parent " + std::to_string(par[i]) +
                       " differ in material");
      mats.push_back(c_.hex_materials[i]);
      if (n == 1) {
        hexes.push_back(c_.hexes[i]);
      } else {
        const auto lat = lattice(i, par[i]);
        auto& q = hexes.emplace_back();
        for (int k = 0; k < 8; ++k) {
          const auto& r = ref::kCornerRst[k];
          q[k] = lat[lattice_index(r[0] + 1, r[1] + 1, r[2] + 1)];
        }
        if (!tied(lat[13]))
          fail(pl, "parent " + std::to_string(par[i]) + ": its centre " +
                       label(lat[13]) +
                       " is not tied (not tthex's exact export)");
        std::array<std::uint32_t, 18> e;
        bool any = false;
        for (int s = 8; s < 26; ++s) {
          const auto r = ref::slot_rst(s);
          const std::uint32_t p =
              lat[lattice_index(r[0] + 1, r[1] + 1, r[2] + 1)];
          e[s - 8] = tied(p) ? MeshContents::kNoPoint : p;
          any = any || !tied(p);
        }
        if (any)
          extra.emplace_back(static_cast<std::uint32_t>(hexes.size() - 1), e);
      }
      for (std::uint32_t v : hexes.back()) corner[v] = 1;
      i += n;
    }
    for (const auto& [p, tie] : ties_)
      if (corner[p])
        fail(tie.line, label(p) + " is tied but is a corner of a rebuilt hex");
    c_.hexes = std::move(hexes);
    c_.hex_materials = std::move(mats);
    c_.extra = std::move(extra);
    drop_tied_points();
  }

  // The 27 lattice points of the 8 sub-hexes i..i+7.
  std::array<std::uint32_t, 27> lattice(std::size_t i,
                                        std::int64_t parent) const {
    std::array<std::uint32_t, 27> lat;
    lat.fill(MeshContents::kNoPoint);
    for (int o = 0; o < 8; ++o)
      for (int a = 0; a < 8; ++a) {
        const auto& r = ref::kCornerRst[a];
        const int li = lattice_index((o & 1) + (r[0] + 1) / 2,
                                     ((o >> 1) & 1) + (r[1] + 1) / 2,
                                     ((o >> 2) & 1) + (r[2] + 1) / 2);
        const std::uint32_t p = c_.hexes[i + static_cast<std::size_t>(o)][a];
        if (lat[li] != MeshContents::kNoPoint && lat[li] != p)
          fail(f_.parents_line, "elements " + std::to_string(i + 1) + "-" +
                                    std::to_string(i + 8) + " (parent " +
                                    std::to_string(parent) +
                                    ") are not the 8 sub-hexes of one hex");
        lat[li] = p;
      }
    return lat;
  }

  void drop_tied_points() {
    std::vector<std::uint32_t> to(c_.points.size(), MeshContents::kNoPoint);
    std::size_t k = 0;
    for (std::size_t p = 0; p < c_.points.size(); ++p) {
      if (tied(static_cast<std::uint32_t>(p))) continue;
      to[p] = static_cast<std::uint32_t>(k);
      c_.points[k] = c_.points[p];
      c_.node_ids[k] = c_.node_ids[p];
      ++k;
    }
    c_.points.resize(k);
    c_.node_ids.resize(k);
    for (auto& q : c_.hexes)
      for (auto& v : q) v = to[v];
    for (auto& q : c_.tets)
      for (auto& v : q) v = to[v];
    for (auto& [h, e] : c_.extra)
      for (auto& v : e)
        if (v != MeshContents::kNoPoint) v = to[v];
  }

  void rebuild_constraints() {
    // edge neighbours of every point, sorted
    std::vector<std::vector<std::uint32_t>> nb(c_.points.size());
    for (const auto& q : c_.hexes)
      for (const auto& e : ref::kEdge) {
        nb[q[e[0]]].push_back(q[e[1]]);
        nb[q[e[1]]].push_back(q[e[0]]);
      }
    for (auto& v : nb) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
    // the tied node on all of the given points' edges, not in `not_in`
    // (slot: the slot it would fill, for the message)
    auto common = [&](std::initializer_list<std::uint32_t> pts,
                      const auto& not_in, std::size_t h, int slot) {
      std::uint32_t found = MeshContents::kNoPoint;
      for (std::uint32_t o : nb[*pts.begin()]) {
        if (!tied(o) ||
            std::find(not_in.begin(), not_in.end(), o) != not_in.end())
          continue;
        bool all = true;
        for (std::uint32_t p : pts)
          all = all && std::binary_search(nb[p].begin(), nb[p].end(), o);
        if (!all || !is_mean_of(o, pts)) continue;
        if (found != MeshContents::kNoPoint)
          fail(0, "hex " + std::to_string(h + 1) +
                      ": two tied nodes would fill its slot " +
                      std::to_string(slot) + " (" + label(found) + ", " +
                      label(o) + ")");
        found = o;
      }
      return found;
    };
    std::vector<std::uint8_t> placed(c_.points.size(), 0);
    for (std::size_t h = 0; h < c_.hexes.size(); ++h) {
      const auto& q = c_.hexes[h];
      std::array<std::uint32_t, 18> e;
      e.fill(MeshContents::kNoPoint);
      bool any = false;
      for (int k = 0; k < 12; ++k) {
        const std::uint32_t a = q[ref::kEdge[k][0]], b = q[ref::kEdge[k][1]];
        e[k] = common({a, b}, q, h, 8 + k);
        any = any || e[k] != MeshContents::kNoPoint;
      }
      for (int f = 0; f < 6 && any; ++f) {
        const auto& fe = ref::kFaceEdge[f];
        if (e[fe[0]] == MeshContents::kNoPoint ||
            e[fe[1]] == MeshContents::kNoPoint ||
            e[fe[2]] == MeshContents::kNoPoint ||
            e[fe[3]] == MeshContents::kNoPoint)
          continue;
        e[12 + f] =
            common({e[fe[0]], e[fe[1]], e[fe[2]], e[fe[3]]}, q, h, 20 + f);
      }
      if (!any) continue;
      for (std::uint32_t v : e)
        if (v != MeshContents::kNoPoint) placed[v] = 1;
      c_.extra.emplace_back(static_cast<std::uint32_t>(h), e);
    }
    for (const auto& [p, tie] : ties_)
      if (!placed[p])
        fail(tie.line,
             label(p) +
                 " is tied but hangs on no hex edge or face (for an exact "
                 "export, the TTHEX PARENTS comment is missing)");
  }

  // The deck must be what tthex export writes for the rebuilt mesh: the same
  // hexes (new lattice nodes matched up) and the same ties.
  void verify(const MeshContents& deck, TransitionExport mode) const {
    HexMesh m = hex_mesh_of(c_);
    m.build_adjacency();
    SolverMesh s;
    try {
      s = make_solver_mesh(m, mode);
    } catch (const TopologyError& e) {
      fail(0, std::string("the graded mesh rebuilt from the deck is not fit "
                          "for a solver: ") +
                  e.what());
    }
    auto mismatch = [&](const std::string& what) {
      fail(0,
           "the deck is not what tthex export writes for the graded mesh it "
           "describes (" +
               what + ")");
    };
    if (s.hexes.size() != deck.hexes.size())
      mismatch(std::to_string(deck.hexes.size()) + " hexes, " +
               std::to_string(s.hexes.size()) + " expected");
    std::unordered_map<std::int64_t, std::uint32_t>
        by_label;  // deck label -> point
    for (std::uint32_t p = 0; p < deck.points.size(); ++p)
      by_label[deck.node_ids[p] + 1] = p;
    const auto slots = static_cast<std::int64_t>(m.num_node_slots());
    std::vector<std::uint32_t> to(s.points.size(), MeshContents::kNoPoint);
    for (std::size_t i = 0; i < s.points.size(); ++i)
      if (s.labels[i] <= slots) {
        auto it = by_label.find(s.labels[i]);
        if (it == by_label.end())
          mismatch("node label " + std::to_string(s.labels[i]) + " missing");
        to[i] = it->second;
      }
    for (std::size_t e = 0; e < s.hexes.size(); ++e)
      for (int k = 0; k < 8; ++k) {
        const std::uint32_t sp = s.hexes[e][k], dp = deck.hexes[e][k];
        if (to[sp] == MeshContents::kNoPoint && tied(dp))
          to[sp] = dp;  // a new lattice node
        if (to[sp] != dp)
          mismatch("hex " + std::to_string(e + 1) + ", corner " +
                   std::to_string(k + 1));
      }
    if (s.equations.size() != ties_.size())
      mismatch(std::to_string(ties_.size()) + " tied nodes, " +
               std::to_string(s.equations.size()) + " expected");
    for (const NodeEquation& eq : s.equations) {
      auto it = to[eq.dependent] == MeshContents::kNoPoint
                    ? ties_.end()
                    : ties_.find(to[eq.dependent]);
      if (it == ties_.end())
        mismatch("node label " + std::to_string(s.labels[eq.dependent]) +
                 " is not tied");
      Terms t;
      for (const auto& [q, w] : eq.terms) t[to[q]] += w;
      if (!same(it->second.terms, t))
        mismatch("the tie of " + label(it->first));
    }
  }

  MeshContents& c_;
  const TetFile& f_;
  const std::string& path_;
  std::map<std::uint32_t, Tie> ties_;
  std::vector<std::int64_t> labels_;  // the deck's node ids (label - 1)
};

}  // namespace

void graded_from_deck(MeshContents& c, const TetFile& f,
                      const std::string& path) {
  DeckReader(c, f, path).run();
}

}  // namespace tthex::io
