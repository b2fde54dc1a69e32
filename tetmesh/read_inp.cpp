// tthex -- Abaqus / CalculiX .inp reader: *NODE, *ELEMENT (C3D4*, C3D10*),
// *ELSET (with GENERATE and nested set names), *SOLID SECTION. Keywords and
// set names are case-insensitive; "**" starts a comment line; a keyword line
// or element record ending with a comma continues on the next line.
#include "tetmesh/read_text.h"

#include <algorithm>
#include <map>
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

struct PendingTet {
  std::int64_t id;
  std::array<std::int64_t, 4> nodes;
  std::string elset;  // upper case, "" if none
  std::size_t line;
};

struct Section {
  std::string elset, material;
  std::size_t line;
};

class InpReader {
 public:
  InpReader(const std::string& path, std::string_view text)
      : path_(path), lines_(text, path), b_(path),
        set_budget_(std::max<std::size_t>(text.size() * 16, 1u << 24)) {}

  TetFile read() {
    bool have = lines_.next();
    while (have) {
      const std::string_view l = tetio::trim(lines_.line());
      if (l.empty() || l.rfind("**", 0) == 0) {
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
      std::string val =
          eq == std::string_view::npos
              ? std::string()
              : std::string(tetio::trim(f.substr(eq + 1)));
      k.params[key] = val;
    }
    return k;
  }

  // Skips data lines up to the next keyword; returns whether a line is
  // current.
  bool skip_data() {
    while (true) {
      const std::string_view l = tetio::trim(lines_.line());
      if (!l.empty() && l[0] == '*' && l.rfind("**", 0) != 0) return true;
      if (!lines_.next()) return false;
    }
  }

  // Calls f(fields) for every data line of the current keyword.
  template <class F>
  bool each_data_line(F f) {
    do {
      const std::string_view l = tetio::trim(lines_.line());
      if (l.empty() || l.rfind("**", 0) == 0) continue;
      if (l[0] == '*') return true;
      tetio::split(l, fields_, true);
      f(l);
    } while (lines_.next());
    return false;
  }

  bool nodes(const Keyword& k) {
    if (k.params.count("SYSTEM") && tetio::upper(k.params.at("SYSTEM")) != "R")
      tetio::fail_line(path_, k.line, "*NODE, SYSTEM=" + k.params.at("SYSTEM") +
                                          " is not supported");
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
      pending_.push_back(
          {rec[0], {rec[1], rec[2], rec[3], rec[4]}, elset, rec_line});
      if (nn == 10) {
        ++b_.out().quadratic_tets;
        b_.add_midside(rec.begin() + 5, rec.end());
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

  TetFile finish() {
    std::unordered_map<std::int64_t, std::uint32_t> index;
    index.reserve(pending_.size());
    for (const PendingTet& p : pending_) {
      std::array<std::uint32_t, 4> q{};
      for (std::size_t a = 0; a < 4; ++a)
        q[a] = b_.node(p.nodes[a], p.id, p.line);
      int mat = 0;
      if (sections_.empty() && !p.elset.empty()) mat = elset_order_[p.elset];
      index.emplace(p.id, static_cast<std::uint32_t>(b_.out().tets.size()));
      b_.add_tet(p.id, q, mat, p.line);
    }
    TetFile& out = b_.out();
    if (sections_.empty()) {
      for (const auto& [m, n] : elset_names_) out.material_names[m] = n;
    } else {
      std::vector<std::uint8_t> done(out.tets.size(), 0);
      for (std::size_t s = 0; s < sections_.size(); ++s) {
        const int mat = static_cast<int>(s) + 1;
        auto it = sets_.find(sections_[s].elset);
        if (it == sets_.end())
          tetio::fail_line(path_, sections_[s].line,
                           "*SOLID SECTION names undefined element set '" +
                               sections_[s].elset + "'");
        out.material_names[mat] = sections_[s].material;
        for (std::int64_t id : it->second) {
          auto t = index.find(id);
          if (t == index.end() || done[t->second]) continue;
          done[t->second] = 1;
          out.materials[t->second] = mat;
        }
      }
    }
    return b_.take("inp");
  }

  const std::string& path_;
  Lines lines_;
  Builder b_;
  std::vector<std::string_view> fields_;
  std::vector<PendingTet> pending_;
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
