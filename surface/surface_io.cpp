// STL and OFF input into an indexed triangle soup.
//
// Why not OpenMesh::IO::read_mesh: OpenMesh reads into a halfedge mesh and
// silently drops every face that would make an edge non-manifold ("complex
// edge"), and its STL reader guesses the encoding from the leading "solid".
// Both would hide exactly the defects check_solid() must report, so we read
// the files ourselves into a triangle soup whose exactly-equal vertices are
// merged (hash map on the coordinate bits); nothing is ever dropped.

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_map>

#include "core/error.h"
#include "core/file_io.h"
#include "surface/surface.h"

namespace tthex {

namespace {

[[noreturn]] void fail_line(const std::string& file, std::size_t line,
                            const std::string& what) {
  throw InvalidInput(file + ": line " + std::to_string(line) + ": " + what);
}

[[noreturn]] void fail_byte(const std::string& file, std::size_t offset,
                            const std::string& what) {
  throw InvalidInput(file + ": byte " + std::to_string(offset) + ": " + what);
}

std::string quoted(std::string_view tok) {
  std::string s;
  for (char c : tok.substr(0, 40))
    s += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
  if (tok.size() > 40) s += "...";
  return "'" + s + "'";
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' ||
         c == '\v';
}

// Parses a whole token as a finite double; false on anything else.
enum class NumStatus { kOk, kNotNumber, kNotFinite };
NumStatus parse_double(std::string_view tok, double& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const char* end = tok.data() + tok.size();
  const auto r = std::from_chars(tok.data(), end, v);
  if (tok.empty() || r.ec == std::errc::invalid_argument || r.ptr != end)
    return NumStatus::kNotNumber;
  if (r.ec == std::errc::result_out_of_range || !std::isfinite(v))
    return NumStatus::kNotFinite;
  return NumStatus::kOk;
}

// Parses a whole token as a non-negative integer (up to 2^63).
bool parse_count(std::string_view tok, std::uint64_t& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const char* end = tok.data() + tok.size();
  const auto r = std::from_chars(tok.data(), end, v);
  return !tok.empty() && r.ec == std::errc() && r.ptr == end;
}

// Merges exactly-equal points (+0 and -0 are equal).
class PointMerger {
 public:
  explicit PointMerger(TriSurface& s) : s_(s) {}
  void reserve(std::size_t n) { map_.reserve(n); }
  std::uint32_t add(double x, double y, double z) {
    const Key k{x + 0.0, y + 0.0, z + 0.0};
    auto [it, fresh] =
        map_.try_emplace(k, static_cast<std::uint32_t>(s_.points.size()));
    if (fresh) s_.points.emplace_back(k[0], k[1], k[2]);
    return it->second;
  }

 private:
  using Key = std::array<double, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const noexcept {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (double d : k) {
        h ^= std::bit_cast<std::uint64_t>(d) + 0x9e3779b97f4a7c15ull +
             (h << 6) + (h >> 2);
      }
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  TriSurface& s_;
  std::unordered_map<Key, std::uint32_t, Hash> map_;
};

// Whitespace tokenizer that tracks line numbers.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : t_(text) {}
  // Next token, or empty at the end; line() is then the token's line.
  std::string_view next() {
    while (pos_ < t_.size() && is_space(t_[pos_])) {
      if (t_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t b = pos_;
    while (pos_ < t_.size() && !is_space(t_[pos_])) ++pos_;
    return t_.substr(b, pos_ - b);
  }
  // Skips to the end of the current line.
  void skip_line() {
    while (pos_ < t_.size() && t_[pos_] != '\n') ++pos_;
  }
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  std::string_view t_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool looks_binary(std::string_view data) {
  const std::size_t n = std::min<std::size_t>(data.size(), 4096);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(data[i]);
    if (c == 0 || (c < 32 && !is_space(data[i])) || c == 127) return true;
  }
  return false;
}

TriSurface read_stl_binary(const std::string& file, std::string_view d,
                           std::uint32_t n) {
  static_assert(std::endian::native == std::endian::little,
                "binary STL reading assumes a little-endian machine");
  TriSurface s;
  PointMerger merge(s);
  s.triangles.reserve(n);
  merge.reserve(n / 2 + 3);
  for (std::uint32_t t = 0; t < n; ++t) {
    const std::size_t off = 84 + 50 * static_cast<std::size_t>(t);
    float f[12];  // normal, 3 vertices
    std::memcpy(f, d.data() + off, sizeof f);
    std::array<std::uint32_t, 3> tri;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(f[3 + 3 * k + c]))
          fail_byte(file, off + 12 + 12 * k + 4 * c,
                    "triangle " + std::to_string(t) +
                        ": non-finite coordinate (binary STL)");
      tri[k] = merge.add(f[3 + 3 * k], f[4 + 3 * k], f[5 + 3 * k]);
    }
    s.triangles.push_back(tri);
  }
  return s;
}

// ASCII STL: solids of facets, keywords in any case.
class StlAsciiReader {
 public:
  StlAsciiReader(const std::string& file, std::string_view d, TriSurface& s)
      : file_(file), lex_(d), merge_(s), s_(s) {}

  void read() {
    std::string_view tok = lex_.next();
    if (tok.empty()) fail_line(file_, lex_.line(), "empty file");
    while (!tok.empty()) {
      if (!iequals(tok, "solid"))
        fail_line(file_, lex_.line(),
                  "expected 'solid' (ASCII STL), found " + quoted(tok));
      lex_.skip_line();  // the solid's name
      facets();
      tok = lex_.next();
    }
  }

 private:
  // The facets of a solid, up to and with its 'endsolid' line.
  void facets() {
    for (;;) {
      const std::string_view tok = lex_.next();
      if (tok.empty())
        fail_line(file_, lex_.line(),
                  "unexpected end of file: missing 'endsolid'");
      if (iequals(tok, "endsolid")) {
        lex_.skip_line();
        break;
      }
      if (!iequals(tok, "facet"))
        fail_line(file_, lex_.line(),
                  "expected 'facet' or 'endsolid', found " + quoted(tok));
      s_.triangles.push_back(facet());
    }
  }

  // What follows 'facet': [normal nx ny nz] outer loop, the vertices,
  // endloop endfacet.
  std::array<std::uint32_t, 3> facet() {
    const std::size_t facet_line = lex_.line();
    std::string_view tok = lex_.next();
    if (iequals(tok, "normal")) {
      // The normal is ignored (recomputed from the vertices); exporters
      // write NaN normals for slivers, so any number is accepted here.
      for (int c = 0; c < 3; ++c) {
        const std::string_view t = lex_.next();
        double v = 0;
        if (parse_double(t, v) == NumStatus::kNotNumber)
          fail_line(file_, lex_.line(),
                    "expected normal component, found " +
                        (t.empty() ? std::string("end of file") : quoted(t)));
      }
      tok = lex_.next();
    }
    if (!iequals(tok, "outer"))
      fail_line(file_, lex_.line(),
                "expected 'outer loop' after 'facet', found " +
                    (tok.empty() ? std::string("end of file") : quoted(tok)));
    expect("loop", "after 'outer'");
    const std::array<std::uint32_t, 3> tri = loop(facet_line);
    expect("endfacet", "after 'endloop'");
    return tri;
  }

  // The 'vertex x y z' lines up to 'endloop': exactly 3.
  std::array<std::uint32_t, 3> loop(std::size_t facet_line) {
    std::array<std::uint32_t, 3> tri{};
    int k = 0;
    for (;;) {
      const std::string_view tok = lex_.next();
      if (iequals(tok, "endloop")) break;
      if (tok.empty())
        fail_line(file_, lex_.line(),
                  "unexpected end of file: missing 'endloop'");
      if (!iequals(tok, "vertex"))
        fail_line(file_, lex_.line(),
                  "expected 'vertex' or 'endloop', found " + quoted(tok));
      const double x = number("coordinate");
      const double y = number("coordinate");
      const double z = number("coordinate");
      if (k == 3)
        fail_line(file_, lex_.line(),
                  "facet starting on line " + std::to_string(facet_line) +
                      " has more than 3 vertices (STL facets are "
                      "triangles)");
      tri[k++] = merge_.add(x, y, z);
    }
    if (k != 3)
      fail_line(file_, lex_.line(),
                "facet starting on line " + std::to_string(facet_line) +
                    " has " + std::to_string(k) +
                    " vertices (STL facets are triangles)");
    return tri;
  }

  void expect(std::string_view want, std::string_view context) {
    const std::string_view tok = lex_.next();
    if (tok.empty())
      fail_line(file_, lex_.line(),
                "unexpected end of file: expected '" + std::string(want) +
                    "' " + std::string(context));
    if (!iequals(tok, want))
      fail_line(file_, lex_.line(),
                "expected '" + std::string(want) + "' " + std::string(context) +
                    ", found " + quoted(tok));
  }

  double number(const char* what) {
    const std::string_view tok = lex_.next();
    if (tok.empty())
      fail_line(file_, lex_.line(),
                std::string("unexpected end of file: expected ") + what);
    double v = 0;
    switch (parse_double(tok, v)) {
      case NumStatus::kOk:
        return v;
      case NumStatus::kNotFinite:
        fail_line(file_, lex_.line(),
                  std::string("non-finite ") + what + " " + quoted(tok));
      case NumStatus::kNotNumber:
        break;
    }
    fail_line(file_, lex_.line(),
              std::string("expected ") + what + ", found " + quoted(tok));
  }

  const std::string& file_;
  Lexer lex_;
  PointMerger merge_;
  TriSurface& s_;
};

TriSurface read_stl_ascii(const std::string& file, std::string_view d) {
  TriSurface s;
  StlAsciiReader reader(file, d, s);
  // A facet is at least ~100 characters; never reserve beyond the file.
  s.triangles.reserve(d.size() / 100);
  reader.read();
  return s;
}

// OFF input, line by line: a vertex line may carry normals/colours/texture
// coordinates after x y z, and a face line a colour after its indices. '#'
// starts a comment anywhere.
class OffLines {
 public:
  explicit OffLines(std::string_view d) : d_(d) {}
  //! Fills toks with the next non-empty line; false at the end.
  bool next() {
    while (pos_ < d_.size()) {
      std::size_t e = d_.find('\n', pos_);
      if (e == std::string_view::npos) e = d_.size();
      std::string_view line = d_.substr(pos_, e - pos_);
      pos_ = e + 1;
      ++line_no;
      if (auto h = line.find('#'); h != std::string_view::npos)
        line = line.substr(0, h);
      toks.clear();
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        const std::size_t b = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > b) toks.push_back(line.substr(b, i - b));
      }
      if (!toks.empty()) return true;
    }
    return false;
  }
  std::vector<std::string_view> toks;
  std::size_t line_no = 0;

 private:
  std::string_view d_;
  std::size_t pos_ = 0;
};

// The header keyword, [ST][C][N][4][n]OFF; leaves what follows it on its
// line in in.toks.
void read_off_header(const std::string& path, OffLines& in) {
  if (!in.next()) throw InvalidInput(path + ": empty file (no OFF header)");
  const std::vector<std::string_view>& toks = in.toks;
  std::string h(toks[0]);
  std::transform(h.begin(), h.end(), h.begin(),
                 [](unsigned char c) { return std::toupper(c); });
  // [ST][C][N][4][n]OFF: texture, colour, normal prefixes are fine.
  const bool ok_prefix =
      h.size() >= 3 && h.ends_with("OFF") &&
      h.substr(0, h.size() - 3).find_first_not_of("STCN") == std::string::npos;
  if (!ok_prefix) {
    if (h.ends_with("OFF"))
      fail_line(path, in.line_no,
                "unsupported OFF variant " + quoted(toks[0]) +
                    " (only 3D OFF/COFF/NOFF/STOFF are read)");
    fail_line(path, in.line_no,
              "expected an OFF header, found " + quoted(toks[0]));
  }
  if (toks.size() > 1 && iequals(toks[1], "BINARY"))
    fail_line(path, in.line_no, "binary OFF is not supported");
  in.toks.erase(in.toks.begin());
}

// The counts 'vertices faces [edges]', on the header's line or the next;
// refused when a file of `size` bytes cannot hold them.
void read_off_counts(const std::string& path, OffLines& in, std::size_t size,
                     std::uint64_t& nv, std::uint64_t& nf) {
  if (in.toks.empty() && !in.next())
    throw InvalidInput(path + ": line " + std::to_string(in.line_no) +
                       ": unexpected end of file: missing vertex and face "
                       "counts");
  const std::vector<std::string_view>& toks = in.toks;
  std::uint64_t counts[2] = {0, 0};
  if (toks.size() < 2)
    fail_line(path, in.line_no,
              "expected the counts 'vertices faces [edges]' after the OFF "
              "header");
  for (int i = 0; i < 2; ++i)
    if (!parse_count(toks[i], counts[i]))
      fail_line(path, in.line_no,
                std::string("bad ") + (i ? "face" : "vertex") + " count " +
                    quoted(toks[i]));
  nv = counts[0];
  nf = counts[1];
  // Guard allocations: a vertex line takes at least 6 bytes ("0 0 0\n"),
  // a face line at least 8 ("3 0 1 2\n").
  if (nv > size / 6 + 1 || nf > size / 8 + 1)
    fail_line(path, in.line_no,
              "header declares " + std::to_string(nv) + " vertices and " +
                  std::to_string(nf) + " faces, more than a file of " +
                  std::to_string(size) + " bytes can hold");
  if (nv > 0xfffffff0ull) fail_line(path, in.line_no, "too many vertices");
}

// Vertex v of nv: its line's first three numbers.
Point read_off_vertex(const std::string& path, OffLines& in, std::uint64_t v,
                      std::uint64_t nv) {
  if (!in.next())
    fail_line(path, in.line_no,
              "unexpected end of file: expected " + std::to_string(nv) +
                  " vertices, found " + std::to_string(v));
  const std::vector<std::string_view>& toks = in.toks;
  if (toks.size() < 3)
    fail_line(path, in.line_no,
              "vertex " + std::to_string(v) +
                  ": expected 3 coordinates, "
                  "found " +
                  std::to_string(toks.size()));
  Point p;
  for (int c = 0; c < 3; ++c) {
    switch (parse_double(toks[c], p[c])) {
      case NumStatus::kOk:
        break;
      case NumStatus::kNotFinite:
        fail_line(path, in.line_no,
                  "vertex " + std::to_string(v) + ": non-finite coordinate " +
                      quoted(toks[c]));
      case NumStatus::kNotNumber:
        fail_line(path, in.line_no,
                  "vertex " + std::to_string(v) +
                      ": expected a number, "
                      "found " +
                      quoted(toks[c]));
    }
  }
  return p;
}

// Face f of nf: its vertex indices (each < nv) into poly.
void read_off_face(const std::string& path, OffLines& in, std::uint64_t f,
                   std::uint64_t nf, std::uint64_t nv,
                   std::vector<std::uint32_t>& poly) {
  if (!in.next())
    fail_line(path, in.line_no,
              "unexpected end of file: expected " + std::to_string(nf) +
                  " faces, found " + std::to_string(f));
  const std::vector<std::string_view>& toks = in.toks;
  std::uint64_t k = 0;
  if (!parse_count(toks[0], k))
    fail_line(
        path, in.line_no,
        "face " + std::to_string(f) + ": bad vertex count " + quoted(toks[0]));
  if (k < 3)
    fail_line(path, in.line_no,
              "face " + std::to_string(f) + " has " + std::to_string(k) +
                  " vertices (at least 3 needed)");
  if (toks.size() < k + 1)
    fail_line(path, in.line_no,
              "face " + std::to_string(f) + ": expected " + std::to_string(k) +
                  " vertex indices, found " + std::to_string(toks.size() - 1));
  poly.clear();
  for (std::uint64_t i = 1; i <= k; ++i) {
    std::uint64_t idx = 0;
    if (!parse_count(toks[i], idx)) {
      if (!toks[i].empty() && toks[i][0] == '-')
        fail_line(path, in.line_no,
                  "face " + std::to_string(f) + ": negative vertex index " +
                      quoted(toks[i]));
      fail_line(path, in.line_no,
                "face " + std::to_string(f) + ": bad vertex index " +
                    quoted(toks[i]));
    }
    if (idx >= nv)
      fail_line(path, in.line_no,
                "face " + std::to_string(f) + ": vertex index " +
                    std::to_string(idx) + " out of range (" +
                    std::to_string(nv) + " vertices)");
    poly.push_back(static_cast<std::uint32_t>(idx));
  }
}

}  // namespace

TriSurface read_stl(const std::string& path) {
  const std::string data = read_file(path);
  const std::string_view d(data);
  if (d.empty()) throw InvalidInput(path + ": empty file");
  TriSurface s;
  std::uint32_t n = 0;
  if (d.size() >= 84) std::memcpy(&n, d.data() + 80, 4);
  const std::uint64_t binary_size = 84 + 50 * static_cast<std::uint64_t>(n);
  // The size test decides: CAD exporters write binary files whose 80-byte
  // header begins with "solid", so the leading keyword proves nothing.
  if (d.size() >= 84 && d.size() == binary_size) {
    s = read_stl_binary(path, d, n);
  } else {
    std::size_t b = 0;
    while (b < d.size() && is_space(d[b])) ++b;
    const bool solid = d.size() - b >= 5 && iequals(d.substr(b, 5), "solid");
    if (b == d.size())
      throw InvalidInput(path + ": empty file (only whitespace)");
    if (!solid || looks_binary(d)) {
      if (d.size() < 84)
        fail_byte(path, 0,
                  "not an STL file: no 'solid' keyword (ASCII STL) and "
                  "shorter than the 84-byte binary STL header");
      fail_byte(path, 80,
                "neither ASCII STL nor binary STL: the binary header "
                "declares " +
                    std::to_string(n) + " triangles, which need " +
                    std::to_string(binary_size) + " bytes, but the file has " +
                    std::to_string(d.size()) +
                    (d.size() < binary_size ? " (truncated)" : ""));
    }
    s = read_stl_ascii(path, d);
  }
  if (s.triangles.empty())
    throw InvalidInput(path + ": STL file contains no triangles");
  return s;
}

TriSurface read_off(const std::string& path) {
  const std::string data = read_file(path);
  const std::string_view d(data);
  if (d.empty()) throw InvalidInput(path + ": empty file");
  OffLines in(d);
  read_off_header(path, in);
  std::uint64_t nv = 0, nf = 0;
  read_off_counts(path, in, d.size(), nv, nf);
  TriSurface s;
  s.points.reserve(nv);
  s.triangles.reserve(nf);
  for (std::uint64_t v = 0; v < nv; ++v)
    s.points.push_back(read_off_vertex(path, in, v, nv));
  std::vector<std::uint32_t> poly;
  bool polygons = false;
  for (std::uint64_t f = 0; f < nf; ++f) {
    read_off_face(path, in, f, nf, nv, poly);
    // Fan split (exact for convex polygons, which OFF files hold in practice).
    for (std::size_t i = 1; i + 1 < poly.size(); ++i)
      s.triangles.push_back({poly[0], poly[i], poly[i + 1]});
    polygons = polygons || poly.size() > 3;
    s.polygons.push_back(poly);
  }
  if (!polygons) s.polygons.clear();
  if (in.next())
    fail_line(path, in.line_no,
              "unexpected content after the last face (the header declares " +
                  std::to_string(nv) + " vertices and " + std::to_string(nf) +
                  " faces)");
  if (s.triangles.empty())
    throw InvalidInput(path + ": OFF file contains no faces");
  return s;
}

TriSurface read_surface(const std::string& path) {
  const std::string ext = extension(path);
  if (ext == ".stl") return read_stl(path);
  if (ext == ".off") return read_off(path);
  throw InvalidInput(path + ": unknown surface file extension '" + ext +
                     "' (expected .stl or .off)");
}

}  // namespace tthex
