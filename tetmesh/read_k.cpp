// tthex -- LS-DYNA keyword (.k, .key) reader: *NODE, *ELEMENT_SOLID (8-node
// hexes; a tet is 8 nodes with n4 repeated, or 4), *PART (the material),
// *CONSTRAINED_LINEAR_GLOBAL, and the "$ TTHEX PARENTS" table of tthex's
// exact export. Cards are fixed-width (I8 / E16 for *NODE, I8 for
// *ELEMENT_SOLID, I10 / E10 otherwise) or free format with commas; "$"
// starts a comment line; other keywords are skipped.
#include "tetmesh/read_text_detail.h"

#include <algorithm>
#include <map>

namespace tthex {

using tetio::Builder;
using tetio::Lines;

namespace {

class KReader {
 public:
  KReader(const std::string& path, std::string_view text)
      : path_(path), lines_(text, path), b_(path) {}

  TetFile read() {
    bool have = lines_.next();
    while (have) {
      const std::string_view l = lines_.line();
      if (l.rfind("$", 0) == 0) {
        have = comment(l);
        continue;
      }
      if (tetio::trim(l).empty()) {
        have = lines_.next();
        continue;
      }
      if (l[0] != '*')
        lines_.fail("data line outside any keyword: '" + tetio::printable(l) +
                    "'");
      std::string k = tetio::upper(tetio::trim(l.substr(1)));
      const std::size_t kline = lines_.number();
      have = lines_.next();
      if (k == "END") break;
      if (k == "NODE") {
        have = cards([&](std::size_t ln) { node(ln); });
      } else if (k == "ELEMENT_SOLID") {
        have = cards([&](std::size_t ln) { element(ln); });
      } else if (k == "PART") {
        have = part();
      } else if (k == "CONSTRAINED_LINEAR_GLOBAL") {
        have = constraint(kline);
      } else if (k.rfind("NODE", 0) == 0 || k.rfind("ELEMENT_SOLID", 0) == 0) {
        tetio::fail_line(
            path_, kline,
            "*" + k + " is not supported (*NODE and *ELEMENT_SOLID are)");
      } else if (k.rfind("ELEMENT", 0) ==
                 0) {  // shells, beams, ...: one card each
        have = cards([&](std::size_t) { ++b_.out().skipped_elements; });
      } else {
        have = cards([](std::size_t) {});
      }
    }
    return finish();
  }

 private:
  // Calls f(line) for each card (non-comment data line) up to the next
  // keyword; returns whether a line is current.
  template <class F>
  bool cards(F f) {
    do {
      const std::string_view l = lines_.line();
      if (!l.empty() && l[0] == '*') return true;
      if (parents_header(l)) return true;
      if (l.rfind("$", 0) == 0 || tetio::trim(l).empty()) continue;
      f(lines_.number());
    } while (lines_.next());
    return false;
  }

  // The fields of the current card: comma-separated, or fixed columns of
  // the given widths (the last width repeats).
  void split_card(std::initializer_list<std::size_t> widths,
                  std::size_t count) {
    const std::string_view l = lines_.line();
    fields_.clear();
    if (l.find(',') != std::string_view::npos) {
      tetio::split(l, fields_, true);
      for (auto& f : fields_) f = tetio::trim(f);
      return;
    }
    std::size_t at = 0, w = 0;
    auto it = widths.begin();
    for (std::size_t i = 0; i < count && at < l.size(); ++i) {
      if (it != widths.end()) w = *it++;
      fields_.push_back(tetio::trim(l.substr(at, w)));
      at += w;
    }
    if (at < l.size() && !tetio::trim(l.substr(at)).empty())
      lines_.fail("card has more than " + std::to_string(count) + " fields");
  }

  std::int64_t int_field(std::size_t i, const char* what, std::int64_t def) {
    if (i >= fields_.size() || fields_[i].empty()) return def;
    return tetio::to_int(fields_[i], what, path_, lines_.number());
  }

  void node(std::size_t ln) {
    split_card({8, 16, 16, 16, 8, 8}, 6);
    if (fields_.size() < 4 || fields_[0].empty())
      lines_.fail("*NODE card needs an id and 3 coordinates");
    const std::int64_t id = tetio::to_int(fields_[0], "node id", path_, ln);
    Point p;
    for (int a = 0; a < 3; ++a)
      p[a] = fields_[1 + a].empty()
                 ? 0.0
                 : tetio::to_real(fields_[1 + a], "coordinate", path_, ln);
    b_.add_node(id, p, ln);
  }

  void element(std::size_t ln) {
    split_card({8}, 10);
    if (fields_.size() < 6)
      lines_.fail(
          "*ELEMENT_SOLID card needs eid, pid and 4 or 8 nodes (the one-card "
          "form)");
    std::array<std::int64_t, 10> v{};
    for (std::size_t i = 0; i < 10; ++i)
      v[i] = int_field(i, i < 2 ? "element id" : "node id", 0);
    b_.check_elem_id(v[0], ln);
    // nodes 5-8 absent or all equal to node 4: a tet
    const bool tet =
        (v[6] == 0 && v[7] == 0 && v[8] == 0 && v[9] == 0) ||
        (v[6] == v[5] && v[7] == v[5] && v[8] == v[5] && v[9] == v[5]);
    std::array<std::int64_t, 8> n;
    std::copy(v.begin() + 2, v.end(), n.begin());
    std::array<std::int64_t, 8> s = n;
    std::sort(s.begin(), s.end());
    if (!tet && std::adjacent_find(s.begin(), s.end()) != s.end()) {
      ++b_.out().skipped_elements;  // a wedge or pyramid written as a hex
      return;
    }
    pending_.push_back({v[0], n, v[1], tet, ln});
  }

  bool part() {
    // pairs of cards: a title, then pid secid mid ...
    bool title = true;
    std::string heading;
    return cards([&](std::size_t ln) {
      if (title) {
        heading = std::string(tetio::trim(lines_.line()));
        title = false;
        return;
      }
      split_card({10}, 8);
      const std::int64_t pid = int_field(0, "part id", -1);
      if (pid < 0) tetio::fail_line(path_, ln, "*PART card needs a part id");
      parts_[pid] = heading;
      title = true;
    });
  }

  bool constraint(std::size_t kline) {
    bool first = true;
    TetFile::Equation eq;
    eq.line = static_cast<std::uint32_t>(kline);
    const bool have = cards([&](std::size_t ln) {
      split_card({10}, 3);
      if (first) {  // LCID
        int_field(0, "constraint id", 0);
        first = false;
        return;
      }
      if (fields_.size() < 3)
        lines_.fail("*CONSTRAINED_LINEAR_GLOBAL card needs NID, DOF, COEF");
      const std::int64_t nid = int_field(0, "node id", -1);
      const std::int64_t dof = int_field(1, "dof", -1);
      const double c = tetio::to_real(fields_[2], "coefficient", path_, ln);
      if (dof < 1 || dof > 6)
        lines_.fail("dof " + std::to_string(dof) + " out of range");
      eq.dof = eq.terms.empty() || eq.dof == dof ? static_cast<int>(dof) : 0;
      terms_.emplace_back(nid, ln);
      eq.terms.emplace_back(0, c);
    });
    if (first)
      tetio::fail_line(path_, kline,
                       "*CONSTRAINED_LINEAR_GLOBAL without its LCID card");
    if (eq.terms.empty())
      tetio::fail_line(path_, kline,
                       "*CONSTRAINED_LINEAR_GLOBAL without terms");
    eq_terms_.push_back(terms_.size() - eq.terms.size());
    b_.out().equations.push_back(std::move(eq));
    return have;
  }

  static bool parents_header(std::string_view l) {
    return tetio::upper(l.substr(0, std::min<std::size_t>(l.size(), 15))) ==
           "$ TTHEX PARENTS";
  }

  // "$ TTHEX PARENTS n", then comment cards of n comma-separated ids.
  bool comment(std::string_view l) {
    if (!parents_header(l)) return lines_.next();
    const std::size_t ln = lines_.number();
    if (b_.out().parents_line) lines_.fail("a second TTHEX PARENTS table");
    std::vector<std::string_view> f;
    tetio::split(l.substr(15), f, false);
    if (f.size() != 1)
      lines_.fail("TTHEX PARENTS: expected the number of elements");
    const std::int64_t n = tetio::to_int(f[0], "number of elements", path_, ln);
    tetio::check_count(n, 2, lines_.bytes_left(), "parent", path_, ln);
    b_.out().parents_line = static_cast<std::uint32_t>(ln);
    auto& out = b_.out().hex_parents;
    while (static_cast<std::int64_t>(out.size()) < n) {
      if (!lines_.next() || lines_.line().rfind("$", 0) != 0)
        tetio::fail_line(path_, lines_.number(),
                         "TTHEX PARENTS: " + std::to_string(n) +
                             " ids announced, " + std::to_string(out.size()) +
                             " given");
      tetio::split(lines_.line().substr(1), fields_, true);
      for (std::string_view x : fields_) {
        if (tetio::trim(x).empty()) continue;
        if (static_cast<std::int64_t>(out.size()) == n)
          lines_.fail("TTHEX PARENTS: more than the " + std::to_string(n) +
                      " ids announced");
        out.push_back(
            tetio::to_int(tetio::trim(x), "parent id", path_, lines_.number()));
      }
    }
    return lines_.next();
  }

  TetFile finish() {
    TetFile& out = b_.out();
    // materials: a part named MAT<N>[_NAME] (tthex export) is material N,
    // any other part its part id
    std::map<std::int64_t, int> mat;
    bool named = true;
    std::map<int, std::string> names;
    for (const auto& [pid, title] : parts_) {
      int id = 0;
      std::string n;
      named = named && tetio::named_material(title, id, n) && !names.count(id);
      if (named) names[id] = n;
      mat[pid] = id;
    }
    for (const auto& [pid, title] : parts_) {
      if (!named) {
        mat[pid] = static_cast<int>(pid);
        if (!title.empty()) out.material_names[static_cast<int>(pid)] = title;
      } else if (!names[mat[pid]].empty()) {
        out.material_names[mat[pid]] = names[mat[pid]];
      }
    }
    for (const Pending& p : pending_) {
      auto it = mat.find(p.pid);
      const int m = it != mat.end() ? it->second : static_cast<int>(p.pid);
      if (p.tet) {
        std::array<std::uint32_t, 4> q;
        for (int a = 0; a < 4; ++a) q[a] = b_.node(p.nodes[a], p.id, p.line);
        b_.add_tet(p.id, q, m, p.line);
      } else {
        std::array<std::uint32_t, 8> q;
        for (int a = 0; a < 8; ++a) q[a] = b_.node(p.nodes[a], p.id, p.line);
        b_.add_hex(p.id, q, m, p.line);
      }
    }
    for (std::size_t e = 0; e < out.equations.size(); ++e)
      for (std::size_t t = 0; t < out.equations[e].terms.size(); ++t) {
        const auto& [nid, ln] = terms_[eq_terms_[e] + t];
        if (!b_.has_node(nid))
          tetio::fail_line(path_, ln,
                           "*CONSTRAINED_LINEAR_GLOBAL names missing node " +
                               std::to_string(nid));
        out.equations[e].terms[t].first = b_.node(nid, 0, ln);
      }
    return b_.take("k");
  }

  struct Pending {
    std::int64_t id;
    std::array<std::int64_t, 8> nodes;
    std::int64_t pid;
    bool tet;
    std::size_t line;
  };
  const std::string& path_;
  Lines lines_;
  Builder b_;
  std::vector<std::string_view> fields_;
  std::vector<Pending> pending_;
  std::map<std::int64_t, std::string> parts_;
  std::vector<std::pair<std::int64_t, std::size_t>> terms_;  // node id, line
  std::vector<std::size_t> eq_terms_;  // first term of each equation
};

}  // namespace

TetFile read_k(const std::string& path, std::string_view text) {
  return KReader(path, text).read();
}

}  // namespace tthex
