// tthex -- I-DEAS universal file (.unv) reader: datasets 2411 (nodes), 2412
// (elements: FE id 111 linear tet; 118 quadratic tet read as its corners),
// 2467/2477 (groups, used as materials); every other dataset is skipped.
// Reals may carry Fortran D exponents.
#include "tetmesh/read_text_detail.h"

#include <limits>
#include <map>
#include <unordered_map>

namespace tthex {

using tetio::Builder;
using tetio::Lines;

namespace {

bool is_delimiter(std::string_view l) { return tetio::trim(l) == "-1"; }

// 2412: FE descriptor ids of beams, which carry an extra record (orientation
// and cross-section numbers) before their nodes.
bool is_beam(std::int64_t fe) { return fe >= 11 && fe <= 34; }

struct Pending {
  std::int64_t id;
  std::array<std::int64_t, 4> nodes;
  int mat;
  std::size_t line;
};

class UnvReader {
 public:
  UnvReader(const std::string& path, std::string_view text)
      : path_(path), lines_(text, path), b_(path) {}

  TetFile read() {
    bool any = false;
    while (lines_.next()) {
      const std::string_view l = tetio::trim(lines_.line());
      if (l.empty()) continue;
      if (!is_delimiter(l))
        lines_.fail("expected '-1' opening a dataset, found '" +
                    tetio::printable(l) + "'");
      lines_.require_next("a dataset number");
      const std::size_t at = lines_.number();
      tetio::split(lines_.line(), f_, false);
      if (f_.empty())
        lines_.fail("expected a dataset number, found a blank line");
      const std::int64_t ds = tetio::to_int(f_[0], "dataset number", path_, at);
      any = true;
      if (ds == 2411)
        nodes();
      else if (ds == 2412)
        elements();
      else if (ds == 2467 || ds == 2477 || ds == 2435 || ds == 2452)
        groups();
      else
        skip(ds, at);
    }
    if (!any) lines_.fail("no datasets (is this a universal file?)");
    return finish();
  }

 private:
  // Moves to the next line of dataset ds; false at its closing -1.
  bool record(std::int64_t ds, const char* what) {
    if (!lines_.next())
      lines_.fail("unexpected end of file in dataset " + std::to_string(ds) +
                  ", expected " + what + " or '-1'");
    return !is_delimiter(lines_.line());
  }

  void fields(std::size_t n, const char* what) {
    tetio::split(lines_.line(), f_, false);
    if (f_.size() < n)
      lines_.fail(std::string(what) + " needs " + std::to_string(n) +
                  " fields, found " + std::to_string(f_.size()));
  }

  std::int64_t field(std::size_t i, const char* what) {
    return tetio::to_int(f_[i], what, path_, lines_.number());
  }

  void skip(std::int64_t ds, std::size_t at) {
    while (lines_.next())
      if (is_delimiter(lines_.line())) return;
    tetio::fail_line(path_, at,
                     "dataset " + std::to_string(ds) +
                         " is not closed by '-1' (truncated file?)");
  }

  void nodes() {
    while (record(2411, "a node record")) {
      fields(4, "node record 1 (label, coordinate systems, colour)");
      const std::int64_t id = field(0, "node label");
      const std::size_t ln = lines_.number();
      if (!lines_.next() || is_delimiter(lines_.line()))
        lines_.fail("node " + std::to_string(id) +
                    " has no coordinate line (truncated dataset 2411)");
      fields(3, "node coordinates");
      Point p;
      for (int k = 0; k < 3; ++k)
        p[k] = tetio::to_real(f_[static_cast<std::size_t>(k)], "coordinate",
                              path_, lines_.number());
      b_.add_node(id, p, ln);
    }
  }

  void elements() {
    while (record(2412, "an element record")) {
      fields(6, "element record 1 (label, FE id, properties, colour, nodes)");
      const std::size_t ln = lines_.number();
      const std::int64_t id = field(0, "element label");
      const std::int64_t fe = field(1, "FE descriptor id");
      const std::int64_t mat = field(3, "material property");
      const std::int64_t nn = field(5, "number of nodes");
      if (nn < 1 || nn > 64)
        lines_.fail("element " + std::to_string(id) + " has " +
                    std::to_string(nn) + " nodes");
      if (mat < std::numeric_limits<int>::min() ||
          mat > std::numeric_limits<int>::max())
        lines_.fail("material property out of range");
      if (is_beam(fe)) {
        if (!record(2412, "the beam record"))
          lines_.fail("element " + std::to_string(id) + " is truncated");
      }
      std::vector<std::int64_t> nodes;
      while (nodes.size() < static_cast<std::size_t>(nn)) {
        if (!record(2412, "element nodes"))
          lines_.fail("element " + std::to_string(id) + " has " +
                      std::to_string(nodes.size()) + " of its " +
                      std::to_string(nn) + " nodes (truncated dataset 2412)");
        tetio::split(lines_.line(), f_, false);
        if (f_.empty())
          lines_.fail("blank line in element " + std::to_string(id));
        for (std::size_t i = 0; i < f_.size(); ++i)
          nodes.push_back(field(i, "node label"));
      }
      if (nodes.size() != static_cast<std::size_t>(nn))
        lines_.fail("element " + std::to_string(id) + " lists " +
                    std::to_string(nodes.size()) + " nodes, its record says " +
                    std::to_string(nn));
      if (fe == 111 || fe == 118) {
        const std::size_t want = fe == 111 ? 4 : 10;
        if (nodes.size() != want)
          tetio::fail_line(path_, ln,
                           "tet " + std::to_string(id) + " (FE id " +
                               std::to_string(fe) + ") has " +
                               std::to_string(nn) + " nodes, expected " +
                               std::to_string(want));
        b_.check_elem_id(id, ln);
        Pending p{id,
                  {nodes[0], nodes[1], nodes[2], nodes[3]},
                  static_cast<int>(mat),
                  ln};
        if (fe == 118) {  // c1 m12 c2 m23 c3 m31 m14 m24 m34 c4
          p.nodes = {nodes[0], nodes[2], nodes[4], nodes[9]};
          ++b_.out().quadratic_tets;
          for (int k : {1, 3, 5, 6, 7, 8})
            b_.add_midside(nodes[static_cast<std::size_t>(k)]);
        }
        pending_.push_back(p);
      } else {
        ++b_.out().skipped_elements;
      }
    }
  }

  void groups() {
    while (record(2467, "a group record")) {
      fields(8, "group record 1");
      const std::int64_t num = field(0, "group number");
      const std::int64_t n = field(7, "number of entities");
      tetio::check_count(n, 8, lines_.bytes_left(), "group entity", path_,
                         lines_.number());
      if (num < std::numeric_limits<int>::min() ||
          num > std::numeric_limits<int>::max())
        lines_.fail("group number out of range");
      if (!record(2467, "the group name"))
        lines_.fail("group " + std::to_string(num) + " has no name");
      const std::string name(tetio::trim(lines_.line()));
      std::int64_t got = 0;
      std::vector<std::int64_t> elems;
      while (got < n) {
        if (!record(2467, "group entities"))
          lines_.fail("group " + std::to_string(num) + " lists " +
                      std::to_string(got) + " of its " + std::to_string(n) +
                      " entities");
        tetio::split(lines_.line(), f_, false);
        if (f_.empty() || f_.size() % 4 != 0)
          lines_.fail("group entity line needs 4 or 8 fields");
        for (std::size_t i = 0; i < f_.size(); i += 4, ++got) {
          const std::int64_t type = field(i, "entity type");
          const std::int64_t tag = field(i + 1, "entity tag");
          if (type == 8) elems.push_back(tag);
        }
      }
      if (got != n)
        lines_.fail("group " + std::to_string(num) + " lists more than its " +
                    std::to_string(n) + " entities");
      if (!elems.empty())
        groups_.push_back({static_cast<int>(num), name, std::move(elems)});
    }
  }

  TetFile finish() {
    std::unordered_map<std::int64_t, std::uint32_t> index;
    for (const Pending& p : pending_) {
      std::array<std::uint32_t, 4> q{};
      for (std::size_t a = 0; a < 4; ++a)
        q[a] = b_.node(p.nodes[a], p.id, p.line);
      index.emplace(p.id, static_cast<std::uint32_t>(b_.out().tets.size()));
      b_.add_tet(p.id, q, p.mat, p.line);
    }
    TetFile& out = b_.out();
    bool grouped = false;
    std::vector<std::uint8_t> done(out.tets.size(), 0);
    for (const Group& g : groups_) {
      bool used = false;
      for (std::int64_t e : g.elems) {
        auto it = index.find(e);
        if (it == index.end() || done[it->second]) continue;
        if (!grouped) {  // groups replace the material property numbers
          for (int& m : out.materials) m = 0;
          grouped = true;
        }
        done[it->second] = 1;
        out.materials[it->second] = g.num;
        used = true;
      }
      if (used) out.material_names[g.num] = g.name;
    }
    return b_.take("unv");
  }

  struct Group {
    int num;
    std::string name;
    std::vector<std::int64_t> elems;
  };

  const std::string& path_;
  Lines lines_;
  Builder b_;
  std::vector<std::string_view> f_;
  std::vector<Pending> pending_;
  std::vector<Group> groups_;
};

}  // namespace

TetFile read_unv(const std::string& path, std::string_view text) {
  return UnvReader(path, text).read();
}

}  // namespace tthex
