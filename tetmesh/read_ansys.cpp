// tthex -- ANSYS readers: the .cdb archive (NBLOCK / EBLOCK, fixed-width
// records laid out by their Fortran format lines) and the PREP7 command form
// (.ans: N, E, EN, TYPE, MAT, ET) that Pro/ENGINEER exported. Both files may
// mix the two; other commands are skipped. Tets are 4- or 10-node elements,
// or the degenerate brick form I,J,K,K,L,L,L,L (8 or 20 nodes).
#include "tetmesh/read_text_detail.h"

#include <limits>
#include <unordered_map>

namespace tthex {

using tetio::Builder;
using tetio::Lines;

namespace {

struct Field {
  bool real;
  std::size_t width;
};

struct Pending {
  std::int64_t id;
  std::array<std::int64_t, 4> nodes;
  int mat;
  std::size_t line;
};

bool starts_with_ci(std::string_view l, std::string_view p) {
  if (l.size() < p.size()) return false;
  return tetio::upper(l.substr(0, p.size())) == p;
}

class AnsysReader {
 public:
  AnsysReader(const std::string& path, std::string_view text, const char* fmt)
      : path_(path), lines_(text, path), b_(path), format_(fmt) {}

  TetFile read() {
    bool have = lines_.next();
    while (have) {
      const std::string_view l = tetio::trim(lines_.line());
      if (starts_with_ci(l, "NBLOCK"))
        nblock();
      else if (starts_with_ci(l, "EBLOCK"))
        eblock();
      else if (!l.empty() && l[0] != '!' && l[0] != '/')
        command(l);
      have = lines_.next();
    }
    return finish();
  }

 private:
  std::int64_t to_int(std::string_view t, const char* what) {
    return tetio::to_int(t, what, path_, lines_.number());
  }

  // "(3i9,6e21.13e3)" -> fields
  std::vector<Field> format_line(const char* block) {
    lines_.require_next((std::string(block) + " format line").c_str());
    std::string_view l = tetio::trim(lines_.line());
    if (l.size() < 2 || l.front() != '(' || l.back() != ')')
      lines_.fail(std::string("expected the ") + block +
                  " Fortran format line such as (3i9,6e21.13e3), found '" +
                  tetio::printable(l) + "'");
    std::vector<Field> out;
    tetio::split(l.substr(1, l.size() - 2), f_, true);
    for (std::string_view item : f_) {
      std::size_t i = 0;
      std::int64_t rep = 0;
      // digits beyond 1000 are read but no longer accumulated (no overflow;
      // found by fuzz_cdb): the count is refused below
      while (i < item.size() && item[i] >= '0' && item[i] <= '9') {
        if (rep < 1000) rep = rep * 10 + (item[i] - '0');
        ++i;
      }
      if (i == 0) rep = 1;
      if (i >= item.size() || rep < 1 || rep > 64)
        lines_.fail("bad format item '" + tetio::printable(item) + "'");
      const char kind = static_cast<char>(item[i] | 0x20);
      if (kind != 'i' && kind != 'e' && kind != 'f' && kind != 'g' &&
          kind != 'd')
        lines_.fail("bad format item '" + tetio::printable(item) + "'");
      ++i;
      std::int64_t w = 0;
      const std::size_t wb = i;
      while (i < item.size() && item[i] >= '0' && item[i] <= '9' && w < 1000)
        w = w * 10 + (item[i++] - '0');
      if (i == wb || w < 1 || w > 100)
        lines_.fail("bad format item '" + tetio::printable(item) + "'");
      for (std::int64_t r = 0; r < rep; ++r)
        out.push_back({kind != 'i', static_cast<std::size_t>(w)});
      if (out.size() > 256) lines_.fail("format line too long");
    }
    if (out.empty()) lines_.fail("empty format line");
    return out;
  }

  // Fixed-width fields of the current line; an empty or absent field is "".
  void fixed(const std::vector<Field>& fmt, std::size_t from,
             std::vector<std::string_view>& out) {
    out.clear();
    const std::string_view l = lines_.line();
    std::size_t c = 0;
    for (std::size_t k = 0; k < fmt.size(); ++k) {
      const std::size_t w = fmt[k].width;
      const std::string_view f =
          c < l.size() ? tetio::trim(l.substr(c, w)) : std::string_view();
      if (k >= from) out.push_back(f);
      c += w;
    }
    if (c < l.size() && !tetio::trim(l.substr(c)).empty())
      lines_.fail("record is longer than its format line allows: '" +
                  tetio::printable(tetio::trim(l.substr(c))) + "'");
  }

  void nblock() {
    const std::size_t at = lines_.number();
    const std::vector<Field> fmt = format_line("NBLOCK");
    std::size_t ni = 0;
    while (ni < fmt.size() && !fmt[ni].real) ++ni;
    if (ni < 1 || fmt.size() - ni < 1)
      lines_.fail("NBLOCK format needs integer then real fields");
    std::vector<std::string_view> f;
    while (true) {
      if (!lines_.next())
        tetio::fail_line(path_, at,
                         "NBLOCK is not closed by 'N,R5.3,LOC,-1' or '-1' "
                         "(truncated file?)");
      const std::string_view l = tetio::trim(lines_.line());
      if (l == "-1" || starts_with_ci(l, "N,")) return;
      if (l.empty()) continue;
      fixed(fmt, 0, f);
      if (f[0].empty()) lines_.fail("node record without a node id");
      const std::int64_t id = to_int(f[0], "node id");
      for (std::size_t k = 1; k < ni; ++k)
        if (!f[k].empty()) to_int(f[k], "NBLOCK integer field");
      Point p = Point::Zero();  // ANSYS leaves out trailing zero coordinates
      for (std::size_t k = 0; k < 3 && ni + k < f.size(); ++k)
        if (!f[ni + k].empty())
          p[static_cast<int>(k)] =
              tetio::to_real(f[ni + k], "coordinate", path_, lines_.number());
      for (std::size_t k = ni + 3; k < f.size(); ++k)
        if (!f[k].empty())
          tetio::to_real(f[k], "rotation", path_, lines_.number());
      b_.add_node(id, p, lines_.number());
    }
  }

  void eblock() {
    const std::size_t at = lines_.number();
    tetio::split(lines_.line(), f_, true);
    if (f_.size() < 3 || tetio::upper(f_[2]) != "SOLID")
      lines_.fail("only 'EBLOCK,<n>,SOLID' blocks are read");
    const std::vector<Field> fmt = format_line("EBLOCK");
    std::vector<std::string_view> f;
    while (true) {
      if (!lines_.next())
        tetio::fail_line(path_, at,
                         "EBLOCK is not closed by '-1' (truncated file?)");
      const std::string_view l = tetio::trim(lines_.line());
      if (l == "-1") return;
      if (l.empty()) continue;
      fixed(fmt, 0, f);
      const std::size_t ln = lines_.number();
      std::vector<std::int64_t> v;
      for (std::string_view s : f) {
        if (s.empty()) break;
        v.push_back(to_int(s, "EBLOCK field"));
      }
      if (v.size() < 12)
        lines_.fail("EBLOCK record needs 11 fields and its nodes, found " +
                    std::to_string(v.size()) + " fields");
      const std::int64_t nn = v[8];
      if (nn < 1 || nn > 20)
        lines_.fail("element " + std::to_string(v[10]) + " has " +
                    std::to_string(nn) + " nodes");
      std::vector<std::int64_t> nodes(v.begin() + 11, v.end());
      while (nodes.size() < static_cast<std::size_t>(nn)) {
        if (!lines_.next())
          tetio::fail_line(
              path_, ln, "element " + std::to_string(v[10]) + " is truncated");
        const std::string_view cl = tetio::trim(lines_.line());
        if (cl.empty() || cl == "-1")
          lines_.fail("element " + std::to_string(v[10]) + " is truncated");
        fixed(fmt, 0, f);
        for (std::string_view s : f) {
          if (s.empty()) break;
          nodes.push_back(to_int(s, "node id"));
        }
      }
      if (nodes.size() != static_cast<std::size_t>(nn))
        tetio::fail_line(path_, ln,
                         "element " + std::to_string(v[10]) + " lists " +
                             std::to_string(nodes.size()) +
                             " nodes, its record says " + std::to_string(nn));
      element(v[10], nodes, v[0], ln);
    }
  }

  void element(std::int64_t id, const std::vector<std::int64_t>& n,
               std::int64_t mat, std::size_t ln) {
    if (mat < std::numeric_limits<int>::min() ||
        mat > std::numeric_limits<int>::max())
      tetio::fail_line(path_, ln, "material number out of range");
    const std::size_t k = n.size();
    std::array<std::int64_t, 4> c{};
    bool tet = false, quad = false;
    if (k == 4 || k == 10) {
      c = {n[0], n[1], n[2], n[3]};
      tet = true;
      quad = k == 10;
    } else if ((k == 8 || k == 20) && n[2] == n[3] && n[4] == n[5] &&
               n[5] == n[6] && n[6] == n[7]) {
      c = {n[0], n[1], n[2], n[4]};
      tet = true;
      quad = k == 20;
    }
    if (!tet) {
      ++b_.out().skipped_elements;
      return;
    }
    b_.check_elem_id(id, ln);
    if (quad) {
      ++b_.out().quadratic_tets;
      b_.add_midside(n.begin() + (k == 10 ? 4 : 8), n.end());
    }
    pending_.push_back({id, c, static_cast<int>(mat), ln});
    next_elem_ = std::max(next_elem_, id + 1);
  }

  // PREP7 commands: N,id,x,y,z | E,i,j,... | EN,id,i,j,... | EMORE | MAT,m
  void command(std::string_view l) {
    tetio::split(l, f_, true);
    if (f_.empty()) return;
    const std::string cmd = tetio::upper(f_[0]);
    const std::size_t ln = lines_.number();
    if (cmd == "N") {
      if (f_.size() < 2 || f_[1].empty()) lines_.fail("N without a node id");
      if (tetio::upper(f_[1]).rfind("R5", 0) == 0) return;  // N,R5.3,LOC,-1
      const std::int64_t id = to_int(f_[1], "node id");
      Point p = Point::Zero();
      for (std::size_t k = 0; k < 3 && 2 + k < f_.size(); ++k)
        if (!f_[2 + k].empty())
          p[static_cast<int>(k)] =
              tetio::to_real(f_[2 + k], "coordinate", path_, ln);
      b_.add_node(id, p, ln);
    } else if (cmd == "E" || cmd == "EN") {
      std::size_t first = 1;
      std::int64_t id = next_elem_;
      if (cmd == "EN") {
        if (f_.size() < 2) lines_.fail("EN without an element id");
        id = to_int(f_[1], "element id");
        first = 2;
      }
      std::vector<std::int64_t> n;
      for (std::size_t k = first; k < f_.size(); ++k)
        if (!f_[k].empty()) n.push_back(to_int(f_[k], "node id"));
      if (n.empty()) lines_.fail(cmd + " without nodes");
      // EMORE continues an element beyond 8 nodes
      while (true) {
        const Lines::Mark m = lines_.mark();
        if (!lines_.next()) break;
        const std::string_view nl = tetio::trim(lines_.line());
        if (!starts_with_ci(nl, "EMORE")) {
          lines_.reset(m);
          break;
        }
        tetio::split(nl, f_, true);
        for (std::size_t k = 1; k < f_.size(); ++k)
          if (!f_[k].empty()) n.push_back(to_int(f_[k], "node id"));
        if (n.size() > 20) lines_.fail("too many EMORE nodes");
      }
      if (n.size() > 20)
        tetio::fail_line(path_, ln, "element has too many nodes");
      element(id, n, mat_, ln);
    } else if (cmd == "MAT") {
      if (f_.size() < 2 || f_[1].empty()) lines_.fail("MAT without a number");
      const std::int64_t m = to_int(f_[1], "material number");
      if (m < 0 || m > std::numeric_limits<int>::max())
        lines_.fail("material number out of range");
      mat_ = static_cast<int>(m);
    }
  }

  TetFile finish() {
    for (const Pending& p : pending_) {
      std::array<std::uint32_t, 4> q{};
      for (std::size_t a = 0; a < 4; ++a)
        q[a] = b_.node(p.nodes[a], p.id, p.line);
      b_.add_tet(p.id, q, p.mat, p.line);
    }
    return b_.take(format_);
  }

  const std::string& path_;
  Lines lines_;
  Builder b_;
  const char* format_;
  std::vector<std::string_view> f_;
  std::vector<Pending> pending_;
  std::int64_t next_elem_ = 1;
  int mat_ = 1;
};

}  // namespace

TetFile read_cdb(const std::string& path, std::string_view text) {
  return AnsysReader(path, text, "cdb").read();
}

TetFile read_ans(const std::string& path, std::string_view text) {
  return AnsysReader(path, text, "ans").read();
}

}  // namespace tthex
