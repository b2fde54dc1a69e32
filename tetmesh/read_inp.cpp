// tthex -- Abaqus / CalculiX .inp reader: *NODE, *ELEMENT (C3D4*, C3D10*
// tets; C3D8* hexes, C3D20*/C3D27* read as their corners), *ELSET (with
// GENERATE and nested set names), *SOLID SECTION, *EQUATION, and the
// "** TTHEX PARENTS" table of tthex's exact export. Keywords and set names
// are case-insensitive; "**" starts a comment line; a keyword line or
// element record ending with a comma continues on the next line.
// Materials (docs/formats.md): from the *SOLID SECTION element sets; else
// from the separate *ELSET blocks when they partition the volume elements
// (gmsh's PhysicalVolumeN); else one per *ELEMENT block's ELSET.
#include "tetmesh/read_text_detail.h"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

namespace tthex {

using tetio::Builder;
using tetio::Lines;

namespace {

struct Keyword {
  std::string name;                           // upper case, no '*'
  std::map<std::string, std::string> params;  // KEY (upper) -> value
  std::size_t line = 0;
};

struct PendingElement {
  std::int64_t id;
  std::array<std::int64_t, 8> nodes;  // 4 used for a tet
  bool hex;
  std::string elset;  // upper case, "" if none
  std::size_t line;
};

struct PendingEquation {
  std::vector<std::pair<std::int64_t, double>> terms;  // node id, coefficient
  int dof = -1;  // shared by all terms, 0 when they differ
  std::size_t line = 0;
};

struct Section {
  std::string elset, material;
  std::size_t line;
};

class InpReader {
 public:
  InpReader(const std::string& path, std::string_view text)
      : path_(path),
        lines_(text, path),
        b_(path),
        set_budget_(std::max<std::size_t>(text.size() * 16, 1u << 24)) {}

  TetFile read() {
    bool have = lines_.next();
    while (have) {
      const std::string_view l = tetio::trim(lines_.line());
      if (l.empty() || l.rfind("**", 0) == 0) {
        if (parents_header(l)) {
          have = parents(l);
          continue;
        }
        have = lines_.next();
        continue;
      }
      if (l[0] != '*')
        lines_.fail("data line outside any keyword: '" + tetio::printable(l) +
                    "'");
      const Keyword k = keyword();
      have = lines_.next();
      if (k.name == "NODE")
        have = nodes(k);
      else if (k.name == "ELEMENT")
        have = elements(k);
      else if (k.name == "ELSET")
        have = elset(k);
      else if (k.name == "SOLID SECTION")
        have = (section(k), skip_data());
      else if (k.name == "EQUATION")
        have = equation();
      else if (k.name == "INCLUDE")
        tetio::fail_line(path_, k.line, "*INCLUDE is not supported");
      else
        have = skip_data();
    }
    return finish();
  }

 private:
  // Parses the keyword line at lines_ (and its continuation lines).
  Keyword keyword() {
    Keyword k;
    k.line = lines_.number();
    std::string text(tetio::trim(lines_.line()).substr(1));
    while (!text.empty() && tetio::trim(text).back() == ',') {
      const Lines::Mark m = lines_.mark();
      if (!lines_.next()) break;
      const std::string_view n = tetio::trim(lines_.line());
      if (n.empty() || n[0] == '*') {
        lines_.reset(m);
        break;
      }
      text += n;
    }
    tetio::split(text, fields_, true);
    if (fields_.empty() || fields_[0].empty())
      tetio::fail_line(path_, k.line, "empty keyword");
    k.name = tetio::upper(fields_[0]);
    // collapse inner runs of blanks ("SOLID  SECTION")
    std::string n;
    for (char c : k.name)
      if (c != ' ' || (!n.empty() && n.back() != ' ')) n += c;
    k.name = n;
    for (std::size_t i = 1; i < fields_.size(); ++i) {
      const std::string_view f = fields_[i];
      if (f.empty()) continue;
      const std::size_t eq = f.find('=');
      std::string key = tetio::upper(tetio::trim(f.substr(0, eq)));
      std::string val = eq == std::string_view::npos
                            ? std::string()
                            : std::string(tetio::trim(f.substr(eq + 1)));
      k.params[key] = val;
    }
    return k;
  }

  static bool parents_header(std::string_view l) {
    return tetio::upper(l.substr(0, std::min<std::size_t>(l.size(), 16))) ==
           "** TTHEX PARENTS";
  }

  // Skips data lines up to the next keyword (or TTHEX PARENTS table);
  // returns whether a line is current.
  bool skip_data() {
    while (true) {
      const std::string_view l = tetio::trim(lines_.line());
      if (!l.empty() && l[0] == '*' &&
          (l.rfind("**", 0) != 0 || parents_header(l)))
        return true;
      if (!lines_.next()) return false;
    }
  }

  // Calls f(fields) for every data line of the current keyword.
  template <class F>
  bool each_data_line(F f) {
    do {
      const std::string_view l = tetio::trim(lines_.line());
      if (parents_header(l)) return true;
      if (l.empty() || l.rfind("**", 0) == 0) continue;
      if (l[0] == '*') return true;
      tetio::split(l, fields_, true);
      f(l);
    } while (lines_.next());
    return false;
  }

  bool nodes(const Keyword& k) {
    if (k.params.count("SYSTEM") && tetio::upper(k.params.at("SYSTEM")) != "R")
      tetio::fail_line(
          path_, k.line,
          "*NODE, SYSTEM=" + k.params.at("SYSTEM") + " is not supported");
    if (k.params.count("INPUT"))
      tetio::fail_line(path_, k.line, "*NODE, INPUT= is not supported");
    return each_data_line([&](std::string_view) {
      const std::size_t ln = lines_.number();
      if (fields_.size() < 2 || fields_.size() > 4)
        lines_.fail("node line needs an id and 1-3 coordinates, found " +
                    std::to_string(fields_.size()) + " fields");
      const std::int64_t id = tetio::to_int(fields_[0], "node id", path_, ln);
      Point p = Point::Zero();
      for (std::size_t a = 1; a < fields_.size(); ++a)
        p[static_cast<int>(a - 1)] =
            fields_[a].empty()
                ? 0.0
                : tetio::to_real(fields_[a], "coordinate", path_, ln);
      b_.add_node(id, p, ln);
    });
  }

  bool elements(const Keyword& k) {
    auto it = k.params.find("TYPE");
    if (it == k.params.end())
      tetio::fail_line(path_, k.line, "*ELEMENT without TYPE=");
    const std::string type = tetio::upper(it->second);
    int nn = 0;
    if (type.rfind("C3D10", 0) == 0)
      nn = 10;
    else if (type.rfind("C3D4", 0) == 0)
      nn = 4;
    else if (type.rfind("C3D20", 0) == 0)
      nn = 20;
    else if (type.rfind("C3D27", 0) == 0)
      nn = 27;
    else if (type.rfind("C3D8", 0) == 0)
      nn = 8;
    const bool hex = nn == 8 || nn == 20 || nn == 27;
    const std::string elset =
        k.params.count("ELSET") ? tetio::upper(k.params.at("ELSET")) : "";
    if (!elset.empty() && !elset_order_.count(elset)) {
      const int m = static_cast<int>(elset_order_.size()) + 1;
      elset_order_[elset] = m;
      elset_names_[m] = k.params.at("ELSET");
    }
    std::vector<std::int64_t> rec;
    std::size_t rec_line = 0;
    bool cont = false;
    const bool have = each_data_line([&](std::string_view l) {
      if (nn == 0) {  // another element kind: count records, not parsed
        if (l.back() != ',') ++b_.out().skipped_elements;
        return;
      }
      if (!cont) {
        rec.clear();
        rec_line = lines_.number();
      }
      for (std::string_view f : fields_)
        rec.push_back(tetio::to_int(f, rec.empty() ? "element id" : "node id",
                                    path_, lines_.number()));
      if (rec.size() > static_cast<std::size_t>(nn) + 1)
        lines_.fail("element " + std::to_string(rec[0]) + " of type " + type +
                    " has " + std::to_string(rec.size() - 1) +
                    " nodes, expected " + std::to_string(nn));
      cont = rec.size() < static_cast<std::size_t>(nn) + 1;
      if (cont) return;
      b_.check_elem_id(rec[0], rec_line);
      PendingElement& pe = pending_.emplace_back();
      pe = {rec[0], {}, hex, elset, rec_line};
      std::copy(rec.begin() + 1, rec.begin() + (hex ? 9 : 5), pe.nodes.begin());
      if (nn == 10) {
        ++b_.out().quadratic_tets;
        b_.add_midside(rec.begin() + 5, rec.end());
      }
      if (nn == 20 || nn == 27) {
        ++b_.out().quadratic_hexes;
        b_.add_midside(rec.begin() + 9, rec.end());
      }
      add_member(elset, rec[0]);
    });
    if (cont)
      tetio::fail_line(path_, rec_line,
                       "element " + std::to_string(rec.empty() ? 0 : rec[0]) +
                           " of type " + type + " has " +
                           std::to_string(rec.empty() ? 0 : rec.size() - 1) +
                           " nodes, expected " + std::to_string(nn));
    return have;
  }

  void add_member(const std::string& set, std::int64_t id) {
    if (set.empty()) return;
    if (++set_members_ > set_budget_)
      lines_.fail("element sets hold more members than the file can define");
    sets_[set].push_back(id);
  }

  bool elset(const Keyword& k) {
    auto it = k.params.find("ELSET");
    if (it == k.params.end() || it->second.empty())
      tetio::fail_line(path_, k.line, "*ELSET without ELSET=");
    const std::string name = tetio::upper(it->second);
    const bool generate = k.params.count("GENERATE") != 0;
    sets_[name];
    if (std::find(elset_blocks_.begin(), elset_blocks_.end(), name) ==
        elset_blocks_.end()) {
      elset_blocks_.push_back(name);
      set_names_[name] = it->second;
    }
    return each_data_line([&](std::string_view) {
      const std::size_t ln = lines_.number();
      if (generate) {
        if (fields_.size() < 2 || fields_.size() > 3)
          lines_.fail("GENERATE line needs start, end[, step]");
        const std::int64_t a = tetio::to_int(fields_[0], "first id", path_, ln);
        const std::int64_t e = tetio::to_int(fields_[1], "last id", path_, ln);
        const std::int64_t s =
            fields_.size() == 3 ? tetio::to_int(fields_[2], "step", path_, ln)
                                : 1;
        if (s <= 0 || e < a) lines_.fail("bad GENERATE range");
        if ((e - a) / s > static_cast<std::int64_t>(set_budget_))
          lines_.fail("GENERATE range too large");
        for (std::int64_t v = a; v <= e; v += s) {
          add_member(name, v);
          if (e - v < s) break;
        }
        return;
      }
      for (std::string_view f : fields_) {
        if (f.empty()) continue;
        if ((f[0] >= '0' && f[0] <= '9') || f[0] == '-' || f[0] == '+') {
          add_member(name, tetio::to_int(f, "element id", path_, ln));
          continue;
        }
        auto s = sets_.find(tetio::upper(f));
        if (s == sets_.end())
          lines_.fail("element set '" + tetio::printable(f) +
                      "' is not defined");
        const std::vector<std::int64_t> copy = s->second;
        for (std::int64_t v : copy) add_member(name, v);
      }
    });
  }

  void section(const Keyword& k) {
    auto e = k.params.find("ELSET");
    auto m = k.params.find("MATERIAL");
    if (e == k.params.end() || e->second.empty())
      tetio::fail_line(path_, k.line, "*SOLID SECTION without ELSET=");
    sections_.push_back({tetio::upper(e->second),
                         m == k.params.end() ? e->second : m->second, k.line});
  }

  // *EQUATION: a line with the number of terms, then the terms (node, dof,
  // coefficient), any number per line; repeated.
  bool equation() {
    const std::size_t kline = lines_.number();
    std::int64_t want = -1;
    PendingEquation eq;
    const bool have = each_data_line([&](std::string_view) {
      const std::size_t ln = lines_.number();
      std::vector<std::string_view> f;
      for (std::string_view x : fields_)
        if (!tetio::trim(x).empty()) f.push_back(tetio::trim(x));
      if (want < 0) {
        if (f.size() != 1)
          lines_.fail("*EQUATION: expected the number of terms");
        want = tetio::to_int(f[0], "number of terms", path_, ln);
        if (want < 1 || want > 100000)
          lines_.fail("*EQUATION: number of terms " + std::to_string(want) +
                      " out of range");
        eq = {{}, -1, ln};
        return;
      }
      if (f.size() % 3 != 0)
        lines_.fail("*EQUATION: terms are node, dof, coefficient (" +
                    std::to_string(f.size()) + " fields)");
      for (std::size_t i = 0; i < f.size(); i += 3) {
        const std::int64_t node = tetio::to_int(f[i], "node id", path_, ln);
        const std::int64_t dof = tetio::to_int(f[i + 1], "dof", path_, ln);
        const double c = tetio::to_real(f[i + 2], "coefficient", path_, ln);
        if (dof < 1 || dof > 6)
          lines_.fail("*EQUATION: dof " + std::to_string(dof) +
                      " out of range");
        eq.dof = eq.dof == -1 || eq.dof == dof ? static_cast<int>(dof) : 0;
        eq.terms.emplace_back(node, c);
      }
      if (static_cast<std::int64_t>(eq.terms.size()) > want)
        lines_.fail("*EQUATION: more than the " + std::to_string(want) +
                    " terms announced");
      if (static_cast<std::int64_t>(eq.terms.size()) == want) {
        equations_.push_back(std::move(eq));
        want = -1;
      }
    });
    if (want >= 0)
      tetio::fail_line(path_, eq.line ? eq.line : kline,
                       "*EQUATION: " + std::to_string(want) +
                           " terms announced, " +
                           std::to_string(eq.terms.size()) + " given");
    return have;
  }

  // "** TTHEX PARENTS n", then comment lines of n comma-separated ids.
  bool parents(std::string_view head) {
    const std::size_t ln = lines_.number();
    if (!b_.out().hex_parents.empty() || parents_line_)
      lines_.fail("a second TTHEX PARENTS table");
    std::vector<std::string_view> f;
    tetio::split(head.substr(16), f, false);
    if (f.size() != 1)
      lines_.fail("TTHEX PARENTS: expected the number of elements");
    const std::int64_t n = tetio::to_int(f[0], "number of elements", path_, ln);
    tetio::check_count(n, 3, lines_.bytes_left(), "parent", path_, ln);
    parents_line_ = ln;
    auto& out = b_.out().hex_parents;
    while (static_cast<std::int64_t>(out.size()) < n) {
      if (!lines_.next())
        tetio::fail_line(path_, ln,
                         "TTHEX PARENTS: " + std::to_string(n) +
                             " ids announced, " + std::to_string(out.size()) +
                             " given");
      const std::string_view l = tetio::trim(lines_.line());
      if (l.rfind("**", 0) != 0)
        lines_.fail("TTHEX PARENTS: " + std::to_string(n) + " ids announced, " +
                    std::to_string(out.size()) + " given");
      tetio::split(l.substr(2), fields_, true);
      for (std::string_view x : fields_) {
        if (tetio::trim(x).empty()) continue;
        if (static_cast<std::int64_t>(out.size()) == n)
          lines_.fail("TTHEX PARENTS: more than the " + std::to_string(n) +
                      " ids announced");
        out.push_back(
            tetio::to_int(tetio::trim(x), "parent id", path_, lines_.number()));
      }
    }
    b_.out().parents_line = static_cast<std::uint32_t>(ln);
    return lines_.next();
  }

  // Materials: per element index into pending_.
  std::vector<int> materials(
      const std::unordered_map<std::int64_t, std::uint32_t>& index,
      std::map<int, std::string>& names) {
    std::vector<int> mat(pending_.size(), 0);
    // the element sets that make the materials, and a material id for each
    std::vector<std::pair<std::string, std::string>> groups;  // set, name
    if (!sections_.empty()) {
      for (const Section& s : sections_)
        groups.emplace_back(s.elset, s.material);
    } else if (auto p = partition(index); !p.empty()) {
      for (const std::string& set : p)
        groups.emplace_back(set, set_names_[set]);
    } else {
      std::vector<std::pair<int, std::string>> byorder;
      for (const auto& [n, m] : elset_order_) byorder.emplace_back(m, n);
      std::sort(byorder.begin(), byorder.end());
      for (const auto& [m, n] : byorder)
        groups.emplace_back(n, elset_names_[m]);
    }
    std::vector<int> ids;
    std::vector<std::string> gnames;
    std::set<int> seen;
    bool named = true;
    for (const auto& [set, name] : groups) {
      int id = 0;
      std::string n;
      named =
          named && tetio::named_material(name, id, n) && seen.insert(id).second;
      ids.push_back(id);
      gnames.push_back(n);
    }
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const int m = named ? ids[g] : static_cast<int>(g) + 1;
      if (!named || !gnames[g].empty())
        names[m] = named ? gnames[g] : groups[g].second;
      auto it = sets_.find(groups[g].first);
      if (it == sets_.end())
        tetio::fail_line(path_, sections_.empty() ? 0 : sections_[g].line,
                         "*SOLID SECTION names undefined element set '" +
                             groups[g].first + "'");
      for (std::int64_t id : it->second) {
        auto t = index.find(id);
        if (t == index.end() || mat[t->second]) continue;
        mat[t->second] = m ? m : -1;  // -1: material 0, taken
      }
    }
    for (int& m : mat) m = m < 0 ? 0 : m;
    return mat;
  }

  // The separate *ELSET blocks that hold volume elements, when they
  // partition them (every volume element in exactly one); empty otherwise.
  // Sets that hold every volume element (an "all" set) are left out first
  // when there are others.
  std::vector<std::string> partition(
      const std::unordered_map<std::int64_t, std::uint32_t>& index) {
    std::vector<std::string> cand;
    std::vector<std::size_t> count;
    for (const std::string& set : elset_blocks_) {
      std::size_t n = 0;
      for (std::int64_t id : sets_[set]) n += index.count(id);
      if (n) {
        cand.push_back(set);
        count.push_back(n);
      }
    }
    auto is_partition = [&](const std::vector<std::string>& sets) {
      std::vector<std::uint8_t> hit(pending_.size(), 0);
      for (const std::string& set : sets)
        for (std::int64_t id : sets_[set]) {
          auto t = index.find(id);
          if (t == index.end()) continue;
          if (hit[t->second]++) return false;
        }
      return std::find(hit.begin(), hit.end(), 0) == hit.end();
    };
    if (cand.empty()) return {};
    if (is_partition(cand)) return cand;
    std::vector<std::string> some;
    for (std::size_t i = 0; i < cand.size(); ++i)
      if (count[i] < pending_.size()) some.push_back(cand[i]);
    return !some.empty() && is_partition(some) ? some
                                               : std::vector<std::string>();
  }

  TetFile finish() {
    std::unordered_map<std::int64_t, std::uint32_t>
        index;  // element id -> pending
    index.reserve(pending_.size());
    for (std::size_t i = 0; i < pending_.size(); ++i)
      index.emplace(pending_[i].id, static_cast<std::uint32_t>(i));
    TetFile& out = b_.out();
    const std::vector<int> mat = materials(index, out.material_names);
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const PendingElement& p = pending_[i];
      if (p.hex) {
        std::array<std::uint32_t, 8> q{};
        for (std::size_t a = 0; a < 8; ++a)
          q[a] = b_.node(p.nodes[a], p.id, p.line);
        b_.add_hex(p.id, q, mat[i], p.line);
      } else {
        std::array<std::uint32_t, 4> q{};
        for (std::size_t a = 0; a < 4; ++a)
          q[a] = b_.node(p.nodes[a], p.id, p.line);
        b_.add_tet(p.id, q, mat[i], p.line);
      }
    }
    for (const PendingEquation& e : equations_) {
      TetFile::Equation& q = out.equations.emplace_back();
      q.dof = e.dof;
      q.line = static_cast<std::uint32_t>(e.line);
      for (const auto& [id, c] : e.terms) {
        if (!b_.has_node(id))
          tetio::fail_line(
              path_, e.line,
              "*EQUATION names missing node " + std::to_string(id));
        q.terms.emplace_back(b_.node(id, 0, e.line), c);
      }
    }
    return b_.take("inp");
  }

  const std::string& path_;
  Lines lines_;
  Builder b_;
  std::vector<std::string_view> fields_;
  std::vector<PendingElement> pending_;
  std::vector<PendingEquation> equations_;
  std::vector<std::string> elset_blocks_;         // *ELSET names, in order
  std::map<std::string, std::string> set_names_;  // upper -> as written
  std::size_t parents_line_ = 0;
  std::unordered_map<std::string, std::vector<std::int64_t>> sets_;
  std::map<std::string, int> elset_order_;
  std::map<int, std::string> elset_names_;
  std::vector<Section> sections_;
  std::size_t set_budget_, set_members_ = 0;
};

}  // namespace

TetFile read_inp(const std::string& path, std::string_view text) {
  return InpReader(path, text).read();
}

}  // namespace tthex
