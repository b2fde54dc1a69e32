// tthex -- text scanning shared by the tet-mesh readers.
#include "tetmesh/read_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tthex::tetio {

void fail_line(const std::string& file, std::size_t line,
               const std::string& what) {
  throw InvalidInput(file + ": line " + std::to_string(line) + ": " + what);
}

std::string printable(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    s += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (t.size() > 40) s += "...";
  return s;
}

bool Lines::next() {
  if (pos_ >= text_.size()) {
    line_ = {};
    return false;
  }
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string_view::npos) e = text_.size();
  line_ = text_.substr(pos_, e - pos_);
  if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
  pos_ = std::min(e + 1, text_.size());
  ++number_;
  return true;
}

void Lines::require_next(const char* what) {
  if (!next()) fail(std::string("unexpected end of file, expected ") + what);
}

void split(std::string_view s, std::vector<std::string_view>& out,
           bool commas) {
  out.clear();
  auto blank = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  };
  std::size_t i = 0;
  const std::size_t n = s.size();
  if (!commas) {
    while (i < n) {
      while (i < n && blank(s[i])) ++i;
      if (i >= n) break;
      const std::size_t b = i;
      while (i < n && !blank(s[i])) ++i;
      out.push_back(s.substr(b, i - b));
    }
    return;
  }
  // comma-separated, blanks around fields ignored; a trailing comma ends
  // the record without an empty field
  while (true) {
    std::size_t e = s.find(',', i);
    const bool last = e == std::string_view::npos;
    if (last) e = n;
    std::string_view f = s.substr(i, e - i);
    while (!f.empty() && blank(f.front())) f.remove_prefix(1);
    while (!f.empty() && blank(f.back())) f.remove_suffix(1);
    if (!last || !f.empty()) out.push_back(f);
    if (last) break;
    i = e + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' ||
                        s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string upper(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return r;
}

std::int64_t to_int(std::string_view tok, const char* what,
                    const std::string& file, std::size_t line) {
  std::string_view t = tok;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range)
    fail_line(file, line, std::string(what) + " '" + printable(tok) +
                              "' is out of range");
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
    // integers written as reals ("10.0", "1.0e+01"), as TetGen attributes
    // and some exporters do, are accepted when integral
    double d = 0;
    std::string buf(t);
    for (char& c : buf)
      if (c == 'D' || c == 'd') c = 'E';
    auto rd = std::from_chars(buf.data(), buf.data() + buf.size(), d);
    if (!t.empty() && rd.ec == std::errc() &&
        rd.ptr == buf.data() + buf.size() && std::isfinite(d) &&
        d == std::floor(d) && std::fabs(d) < 9.0e15 &&
        buf.find_first_of(".eE") != std::string::npos)
      return static_cast<std::int64_t>(d);
    fail_line(file, line, std::string("expected ") + what + ", found '" +
                              printable(tok) + "'");
  }
  return v;
}

double to_real(std::string_view tok, const char* what, const std::string& file,
               std::size_t line) {
  std::string_view t = tok;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  char buf[64];
  if (t.empty() || t.size() >= sizeof buf)
    fail_line(file, line, std::string("expected ") + what + ", found '" +
                              printable(tok) + "'");
  std::size_t n = 0;
  for (char c : t) buf[n++] = (c == 'D' || c == 'd') ? 'E' : c;
  double v = 0;
  auto r = std::from_chars(buf, buf + n, v);
  if (r.ec == std::errc::result_out_of_range)
    fail_line(file, line, std::string(what) + " '" + printable(tok) +
                              "' is out of range");
  if (r.ec != std::errc() || r.ptr != buf + n)
    fail_line(file, line, std::string("expected ") + what + ", found '" +
                              printable(tok) + "'");
  if (!std::isfinite(v))
    fail_line(file, line,
              std::string(what) + " '" + printable(tok) + "' is not finite");
  return v;
}

void Tokens::skip_space_and_comments() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (comment_ && c == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

std::string_view Tokens::next() {
  skip_space_and_comments();
  tok_line_ = line_;
  const std::size_t b = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
        c == '\v' || (comment_ && c == comment_))
      break;
    ++pos_;
  }
  return text_.substr(b, pos_ - b);
}

std::string_view Tokens::require(const char* what) {
  const std::string_view t = next();
  if (t.empty())
    fail(std::string("unexpected end of file, expected ") + what);
  return t;
}

std::int64_t Tokens::integer(const char* what, std::int64_t lo,
                             std::int64_t hi) {
  const std::int64_t v = integer(what);
  if (v < lo || v > hi)
    fail(std::string(what) + " " + std::to_string(v) + " out of range [" +
         std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

bool Tokens::line_done() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (comment_ && c == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return c == '\n';
    }
  }
  return true;
}

void Tokens::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
}

void check_count(std::int64_t count, std::size_t min_bytes,
                 std::size_t bytes_left, const char* what,
                 const std::string& file, std::size_t line) {
  if (count < 0)
    fail_line(file, line,
              std::string("negative ") + what + " count " +
                  std::to_string(count));
  if (static_cast<std::uint64_t>(count) >
      bytes_left / std::max<std::size_t>(min_bytes, 1) + 1)
    fail_line(file, line,
              std::string(what) + " count " + std::to_string(count) +
                  " exceeds what the file can hold");
}

void Tokens::check_count(std::int64_t count, std::size_t min_bytes,
                         const char* what) const {
  tetio::check_count(count, min_bytes, bytes_left(), what, file_, tok_line_);
}

void Builder::add_node(std::int64_t id, const Point& p, std::size_t line) {
  if (id < 0)
    fail_line(file_, line, "negative node id " + std::to_string(id));
  if (out_.points.size() >= 0xfffffff0u)
    fail_line(file_, line, "too many nodes");
  auto [it, fresh] =
      index_.emplace(id, static_cast<std::uint32_t>(out_.points.size()));
  if (!fresh)
    fail_line(file_, line,
              "duplicate node id " + std::to_string(id) + " (first on line " +
                  std::to_string(out_.node_lines[it->second]) + ")");
  out_.points.push_back(p);
  out_.node_ids.push_back(id);
  out_.node_lines.push_back(static_cast<std::uint32_t>(line));
}

std::uint32_t Builder::node(std::int64_t id, std::int64_t elem,
                            std::size_t line) {
  auto it = index_.find(id);
  if (it == index_.end())
    fail_line(file_, line,
              "element " + std::to_string(elem) + " names missing node " +
                  std::to_string(id));
  return it->second;
}

void Builder::check_elem_id(std::int64_t id, std::size_t line) {
  if (id < 0)
    fail_line(file_, line, "negative element id " + std::to_string(id));
  auto [it, fresh] =
      elem_lines_.emplace(id, static_cast<std::uint32_t>(line));
  if (!fresh)
    fail_line(file_, line,
              "duplicate element id " + std::to_string(id) +
                  " (first on line " + std::to_string(it->second) + ")");
}

void Builder::add_tet(std::int64_t id, const std::array<std::uint32_t, 4>& q,
                      int material, std::size_t line) {
  if (out_.tets.size() >= 0xfffffff0u) fail_line(file_, line, "too many tets");
  out_.tets.push_back(q);
  out_.tet_ids.push_back(id);
  out_.materials.push_back(material);
  out_.tet_lines.push_back(static_cast<std::uint32_t>(line));
}

void Builder::add_hex(std::int64_t id, const std::array<std::uint32_t, 8>& q,
                      int material, std::size_t line) {
  if (out_.hexes.size() >= 0xfffffff0u) fail_line(file_, line, "too many hexes");
  out_.hexes.push_back(q);
  out_.hex_ids.push_back(id);
  out_.hex_materials.push_back(material);
  out_.hex_lines.push_back(static_cast<std::uint32_t>(line));
  ++out_.skipped_elements;  // not a tet
}

TetFile Builder::take(const char* format) {
  out_.format = format;
  std::size_t dropped = 0;
  if (!midside_.empty()) {  // drop midside nodes that no corner uses
    const std::size_t n = out_.points.size();
    std::vector<std::uint8_t> keep(n, 1);
    for (std::int64_t id : midside_) {
      auto it = index_.find(id);
      if (it != index_.end()) keep[it->second] = 0;
    }
    for (const auto& q : out_.tets)
      for (std::uint32_t v : q) keep[v] = 1;
    for (const auto& q : out_.hexes)
      for (std::uint32_t v : q) keep[v] = 1;
    for (const auto& e : out_.equations)
      for (const auto& t : e.terms) keep[t.first] = 1;
    std::vector<std::uint32_t> to(n);
    std::size_t k = 0;
    for (std::size_t v = 0; v < n; ++v) {
      to[v] = static_cast<std::uint32_t>(k);
      if (!keep[v]) continue;
      out_.points[k] = out_.points[v];
      out_.node_ids[k] = out_.node_ids[v];
      out_.node_lines[k] = out_.node_lines[v];
      ++k;
    }
    dropped = n - k;
    out_.points.resize(k);
    out_.node_ids.resize(k);
    out_.node_lines.resize(k);
    for (auto& q : out_.tets)
      for (std::uint32_t& v : q) v = to[v];
    for (auto& q : out_.hexes)
      for (std::uint32_t& v : q) v = to[v];
    for (auto& e : out_.equations)
      for (auto& t : e.terms) t.first = to[t.first];
  }
  if (out_.quadratic_tets || out_.quadratic_hexes)
    out_.warnings.push_back(
        (out_.quadratic_tets ? std::to_string(out_.quadratic_tets) +
                                   " quadratic (10-node) tets read as their 4 corners; "
                             : std::string()) +
        (out_.quadratic_hexes ? std::to_string(out_.quadratic_hexes) +
                                    " quadratic (20/27-node) hexes read as their 8 corners; "
                              : std::string()) +
        std::to_string(dropped) + " midside nodes dropped");
  return std::move(out_);
}

bool named_material(const std::string& set, int& id, std::string& name) {
  const std::string u = upper(set);
  std::size_t p = 0;
  if (u.rfind("PHYSICALVOLUME", 0) == 0) p = 14;
  else if (u.rfind("MAT", 0) == 0) p = 3;
  else return false;
  std::size_t e = p;
  while (e < u.size() && e < p + 9 && u[e] >= '0' && u[e] <= '9') ++e;
  if (e == p || (e < u.size() && (p == 14 || u[e] != '_'))) return false;
  id = std::stoi(u.substr(p, e - p));
  name = p == 3 && e < u.size() ? set.substr(e + 1) : (p == 14 ? set : std::string());
  return true;
}

}  // namespace tthex::tetio
