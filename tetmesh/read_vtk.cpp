// tthex -- VTK legacy .vtk reader (DATASET UNSTRUCTURED_GRID, ASCII or
// BINARY big-endian; file versions 2.0-4.2 with "CELLS n size" and 5.1 with
// OFFSETS/CONNECTIVITY). Tets are VTK_TETRA (10) and VTK_QUADRATIC_TETRA
// (24, corners first); other cells are skipped. Materials come from the cell
// data array gmsh:physical, CellEntityIds, material, mat, MaterialIds or
// medit:ref, in that order of preference.
#include "tetmesh/read_text_detail.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

namespace tthex {

namespace {

constexpr int kVtkTetra = 10;
constexpr int kVtkQuadTetra = 24;

int material_rank(const std::string& name) {
  static const char* pref[] = {"gmsh:physical", "CellEntityIds", "material",
                               "mat",           "MaterialIds",   "medit:ref"};
  for (int i = 0; i < 6; ++i)
    if (name == pref[i]) return i;
  return -1;
}

class VtkReader {
 public:
  VtkReader(const std::string& path, std::string_view text)
      : path_(path), text_(text) {}

  TetFile read() {
    const std::string_view head = line();
    if (head.rfind("# vtk DataFile Version", 0) != 0)
      fail("expected '# vtk DataFile Version x.y' (not a legacy VTK file)");
    const std::string_view ver = tetio::trim(head.substr(22));
    v5_ = !ver.empty() && ver[0] >= '5';
    line();  // title
    const std::string enc = tetio::upper(tetio::trim(line()));
    if (enc == "BINARY")
      binary_ = true;
    else if (enc != "ASCII")
      fail("expected ASCII or BINARY, found '" + tetio::printable(enc) + "'");
    expect("DATASET");
    const std::string_view ds = word("dataset type");
    if (tetio::upper(ds) != "UNSTRUCTURED_GRID")
      fail("only DATASET UNSTRUCTURED_GRID is read, found '" +
           tetio::printable(ds) + "'");
    std::vector<std::int64_t> offsets, conn, types;
    bool have_points = false, have_cells = false;
    while (true) {
      const std::string_view kw = word_or_end();
      if (kw.empty()) break;
      const std::string k = tetio::upper(kw);
      if (k == "POINTS") {
        points();
        have_points = true;
      } else if (k == "CELLS") {
        cells(offsets, conn);
        have_cells = true;
      } else if (k == "CELL_TYPES") {
        const std::int64_t n = count("number of cell types");
        ints(n, 4, types, "cell type");
      } else if (k == "CELL_DATA") {
        cell_data_n_ = count("number of cell data values");
        in_cell_data_ = true;
      } else if (k == "POINT_DATA") {
        count("number of point data values");
        in_cell_data_ = false;
      } else if (k == "SCALARS") {
        scalars();
      } else if (k == "FIELD") {
        field();
      } else if (k == "METADATA") {
        metadata();
      } else {
        fail("unsupported VTK keyword '" + tetio::printable(kw) + "'");
      }
    }
    if (!have_points) fail("no POINTS section");
    if (!have_cells) fail("no CELLS section");
    if (types.size() + 1 != offsets.size())
      fail("CELL_TYPES has " + std::to_string(types.size()) + " entries for " +
           std::to_string(offsets.size() - 1) + " cells");
    return build(offsets, conn, types);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    tetio::fail_line(path_, line_of(pos_), what);
  }
  // Line of byte p; counts on from the last answer (positions mostly grow).
  [[nodiscard]] std::size_t line_of(std::size_t p) const {
    p = std::min(p, text_.size());
    if (p < cache_pos_) cache_pos_ = 0, cache_line_ = 1;
    cache_line_ += static_cast<std::size_t>(
        std::count(text_.begin() + static_cast<std::ptrdiff_t>(cache_pos_),
                   text_.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
    cache_pos_ = p;
    return cache_line_;
  }
  std::string_view line() {
    if (pos_ >= text_.size()) fail("unexpected end of file in the header");
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string_view::npos) e = text_.size();
    std::string_view l = text_.substr(pos_, e - pos_);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    pos_ = std::min(e + 1, text_.size());
    return l;
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' ||
                                   text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
  }
  std::string_view word_or_end() {
    skip_space();
    const std::size_t b = pos_;
    while (pos_ < text_.size() && text_[pos_] != ' ' && text_[pos_] != '\n' &&
           text_[pos_] != '\t' && text_[pos_] != '\r')
      ++pos_;
    return text_.substr(b, pos_ - b);
  }
  std::string_view word(const char* what) {
    const std::string_view w = word_or_end();
    if (w.empty())
      fail(std::string("unexpected end of file, expected ") + what);
    return w;
  }
  void expect(const char* kw) {
    const std::string_view w = word(kw);
    if (tetio::upper(w) != kw)
      fail(std::string("expected ") + kw + ", found '" + tetio::printable(w) +
           "'");
  }
  std::int64_t integer(const char* what) {
    const std::size_t at = (skip_space(), pos_);
    const std::string_view w = word(what);
    return tetio::to_int(w, what, path_, line_of(at));
  }
  std::int64_t count(const char* what) {
    const std::int64_t n = integer(what);
    tetio::check_count(n, binary_ ? 1 : 2, text_.size() - pos_, what, path_,
                       line_of(pos_));
    return n;
  }
  // The binary payload starts after the rest of the keyword line.
  void to_payload() {
    const std::size_t e = text_.find('\n', pos_);
    pos_ = e == std::string_view::npos ? text_.size() : e + 1;
  }
  static std::size_t type_size(const std::string& t) {
    if (t == "DOUBLE" || t == "VTKTYPEINT64" || t == "LONG" ||
        t == "UNSIGNED_LONG" || t == "VTKTYPEUINT64")
      return 8;
    if (t == "FLOAT" || t == "INT" || t == "UNSIGNED_INT" ||
        t == "VTKTYPEINT32")
      return 4;
    if (t == "SHORT" || t == "UNSIGNED_SHORT") return 2;
    if (t == "CHAR" || t == "UNSIGNED_CHAR" || t == "BIT") return 1;
    return 0;
  }
  template <class T>
  T big_endian(std::size_t p) const {
    T v;
    std::memcpy(&v, text_.data() + p, sizeof v);
    if constexpr (std::endian::native == std::endian::little) {
      auto* b = reinterpret_cast<unsigned char*>(&v);
      std::reverse(b, b + sizeof v);
    }
    return v;
  }
  double binary_value(const std::string& type) {
    const std::size_t s = type_size(type);
    if (pos_ + s > text_.size()) fail("unexpected end of file in binary data");
    double v = 0;
    if (type == "DOUBLE")
      v = big_endian<double>(pos_);
    else if (type == "FLOAT")
      v = big_endian<float>(pos_);
    else if (s == 8)
      v = static_cast<double>(big_endian<std::int64_t>(pos_));
    else if (s == 4)
      v = type == "UNSIGNED_INT" ? big_endian<std::uint32_t>(pos_)
                                 : big_endian<std::int32_t>(pos_);
    else if (s == 2)
      v = big_endian<std::int16_t>(pos_);
    else
      v = static_cast<unsigned char>(text_[pos_]);
    pos_ += s;
    return v;
  }
  // n integers of the given type (ASCII: any integer token).
  void ints(std::int64_t n, std::size_t min_bytes,
            std::vector<std::int64_t>& out, const char* what,
            const std::string& type = "INT") {
    tetio::check_count(n, binary_ ? min_bytes : 2, text_.size() - pos_, what,
                       path_, line_of(pos_));
    out.clear();
    out.reserve(static_cast<std::size_t>(n));
    if (binary_) {
      to_payload();
      if (type_size(type) == 0 || type == "FLOAT" || type == "DOUBLE")
        fail("binary integer data of type '" + type + "' is not read");
      for (std::int64_t i = 0; i < n; ++i) {
        const double v = binary_value(type);
        out.push_back(static_cast<std::int64_t>(v));
      }
      return;
    }
    for (std::int64_t i = 0; i < n; ++i) out.push_back(integer(what));
  }

  void points() {
    const std::int64_t n = count("number of points");
    const std::string type = tetio::upper(word("point data type"));
    const std::size_t s = type_size(type);
    if (s == 0)
      fail("unknown point data type '" + tetio::printable(type) + "'");
    tetio::check_count(n, binary_ ? 3 * s : 6, text_.size() - pos_, "point",
                       path_, line_of(pos_));
    if (binary_) to_payload();
    pts_.reserve(static_cast<std::size_t>(n));
    lines_.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      Point p;
      const std::size_t at = (skip_space_if_ascii(), pos_);
      for (int k = 0; k < 3; ++k) {
        if (binary_) {
          p[k] = binary_value(type);
          if (!std::isfinite(p[k]))
            tetio::fail_line(
                path_, line_of(at),
                "point " + std::to_string(i) + " has a non-finite coordinate");
        } else {
          skip_space();
          const std::size_t a = pos_;
          p[k] = tetio::to_real(word("coordinate"), "coordinate", path_,
                                line_of(a));
        }
      }
      pts_.push_back(p);
      lines_.push_back(static_cast<std::uint32_t>(line_of(at)));
    }
  }
  void skip_space_if_ascii() {
    if (!binary_) skip_space();
  }

  void cells(std::vector<std::int64_t>& offsets,
             std::vector<std::int64_t>& conn) {
    cells_line_ = line_of(pos_);
    const std::int64_t a = count("number of cells");
    const std::int64_t b = count("cell list size");
    if (v5_) {  // CELLS nOffsets nConn, then OFFSETS type ..., CONNECTIVITY
      expect("OFFSETS");
      const std::string ot = tetio::upper(word("offset type"));
      ints(a, 4, offsets, "offset", ot);
      expect("CONNECTIVITY");
      const std::string ct = tetio::upper(word("connectivity type"));
      ints(b, 4, conn, "point index", ct);
      if (offsets.empty() || offsets.front() != 0)
        fail("OFFSETS must start with 0");
      for (std::size_t i = 1; i < offsets.size(); ++i)
        if (offsets[i] < offsets[i - 1])
          fail("OFFSETS decrease at cell " + std::to_string(i - 1));
      if (offsets.back() != b)
        fail("OFFSETS end at " + std::to_string(offsets.back()) +
             ", CONNECTIVITY has " + std::to_string(b));
      return;
    }
    std::vector<std::int64_t> raw;
    ints(b, 4, raw, "cell entry");
    offsets.assign(1, 0);
    conn.clear();
    std::size_t i = 0;
    for (std::int64_t c = 0; c < a; ++c) {
      if (i >= raw.size())
        fail("CELLS lists fewer than its " + std::to_string(a) + " cells");
      const std::int64_t k = raw[i++];
      if (k < 0 || static_cast<std::uint64_t>(k) > raw.size() - i)
        fail("cell " + std::to_string(c) + " has a bad point count " +
             std::to_string(k));
      conn.insert(conn.end(), raw.begin() + static_cast<std::ptrdiff_t>(i),
                  raw.begin() + static_cast<std::ptrdiff_t>(i + k));
      i += static_cast<std::size_t>(k);
      offsets.push_back(static_cast<std::int64_t>(conn.size()));
    }
    if (i != raw.size())
      fail("CELLS size " + std::to_string(b) + " does not match its " +
           std::to_string(a) + " cells");
  }

  void take_material(const std::string& name, std::vector<std::int64_t>& v) {
    const int r = material_rank(name);
    if (!in_cell_data_ || r < 0) return;
    if (mat_rank_ >= 0 && r >= mat_rank_) return;
    mat_rank_ = r;
    mats_ = std::move(v);
  }

  // values of a data array: ints when integral types, else skipped reals
  void values(std::int64_t n, const std::string& type,
              const std::string& name) {
    const std::size_t s = type_size(type);
    if (s == 0) fail("unknown data type '" + tetio::printable(type) + "'");
    const bool integral = type != "FLOAT" && type != "DOUBLE";
    tetio::check_count(n, binary_ ? s : 2, text_.size() - pos_, "data value",
                       path_, line_of(pos_));
    std::vector<std::int64_t> v;
    if (binary_) to_payload();
    v.reserve(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      if (binary_) {
        const double d = binary_value(type);
        v.push_back(integral ? static_cast<std::int64_t>(d) : 0);
      } else if (integral) {
        v.push_back(integer("data value"));
      } else {
        skip_space();
        const std::size_t a = pos_;
        const std::string_view w = word("data value");
        // data values may legitimately be nan; only check they are numbers
        if (w != "nan" && w != "NaN" && w != "inf" && w != "-inf")
          tetio::to_real(w, "data value", path_, line_of(a));
      }
    }
    if (integral) take_material(name, v);
  }

  void scalars() {
    const std::string name(word("array name"));
    const std::string type = tetio::upper(word("data type"));
    // optional component count on the same line
    std::int64_t ncomp = 1;
    std::size_t p = pos_;
    while (p < text_.size() && (text_[p] == ' ' || text_[p] == '\t')) ++p;
    if (p < text_.size() && text_[p] >= '0' && text_[p] <= '9')
      ncomp = integer("number of components");
    if (ncomp < 1 || ncomp > 4) fail("bad number of components");
    expect("LOOKUP_TABLE");
    word("lookup table name");
    const std::int64_t n = in_cell_data_ ? cell_data_n_ : point_data_n();
    values(n * ncomp, type, ncomp == 1 ? name : std::string());
  }
  std::int64_t point_data_n() const {
    return static_cast<std::int64_t>(pts_.size());
  }

  void field() {
    word("field name");
    const std::int64_t k = count("number of field arrays");
    for (std::int64_t i = 0; i < k; ++i) {
      const std::string name(word("array name"));
      const std::int64_t nc = count("number of components");
      const std::int64_t nt = count("number of tuples");
      const std::string type = tetio::upper(word("data type"));
      if (nc > 0 && nt > std::numeric_limits<std::int64_t>::max() / nc)
        fail("field array too large");
      values(nc * nt, type, nc == 1 ? name : std::string());
      skip_metadata_if_any();
    }
  }
  void metadata() {
    // METADATA blocks end at a blank line
    const std::size_t e = text_.find("\n\n", pos_);
    pos_ = e == std::string_view::npos ? text_.size() : e + 2;
  }
  void skip_metadata_if_any() {
    const std::size_t save = pos_;
    const std::string_view w = word_or_end();
    if (tetio::upper(w) == "METADATA")
      metadata();
    else
      pos_ = save;
  }

  TetFile build(const std::vector<std::int64_t>& off,
                const std::vector<std::int64_t>& conn,
                const std::vector<std::int64_t>& types) {
    TetFile out;
    out.format = "vtk";
    out.points = std::move(pts_);
    out.node_lines = std::move(lines_);
    out.node_ids.resize(out.points.size());
    for (std::size_t i = 0; i < out.points.size(); ++i)
      out.node_ids[i] = static_cast<std::int64_t>(i);
    const bool use_mats = mat_rank_ >= 0 && mats_.size() == types.size();
    for (std::size_t c = 0; c < types.size(); ++c) {
      const std::int64_t t = types[c];
      const std::int64_t k = off[c + 1] - off[c];
      if (t != kVtkTetra && t != kVtkQuadTetra) {
        ++out.skipped_elements;
        continue;
      }
      if (k != (t == kVtkTetra ? 4 : 10))
        tetio::fail_line(path_, cells_line_,
                         "cell " + std::to_string(c) + " of type " +
                             std::to_string(t) + " has " + std::to_string(k) +
                             " points");
      std::array<std::uint32_t, 4> q{};
      for (std::size_t a = 0; a < 4; ++a) {
        const std::int64_t v = conn[static_cast<std::size_t>(off[c]) + a];
        if (v < 0 || static_cast<std::uint64_t>(v) >= out.points.size())
          tetio::fail_line(path_, cells_line_,
                           "cell " + std::to_string(c) +
                               " names missing point " + std::to_string(v));
        q[a] = static_cast<std::uint32_t>(v);
      }
      int mat = 0;
      if (use_mats) {
        const std::int64_t m = mats_[c];
        if (m < std::numeric_limits<int>::min() ||
            m > std::numeric_limits<int>::max())
          tetio::fail_line(path_, cells_line_, "material out of range");
        mat = static_cast<int>(m);
      }
      if (t == kVtkQuadTetra) ++out.quadratic_tets;
      out.tets.push_back(q);
      out.tet_ids.push_back(static_cast<std::int64_t>(c));
      out.materials.push_back(mat);
      out.tet_lines.push_back(static_cast<std::uint32_t>(cells_line_));
    }
    if (out.quadratic_tets)
      out.warnings.push_back(std::to_string(out.quadratic_tets) +
                             " quadratic (10-node) tets read as their 4 "
                             "corners; midside nodes are unused");
    return out;
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t pos_ = 0;
  mutable std::size_t cache_pos_ = 0, cache_line_ = 1;
  bool v5_ = false, binary_ = false, in_cell_data_ = false;
  std::int64_t cell_data_n_ = 0;
  std::size_t cells_line_ = 0;
  std::vector<Point> pts_;
  std::vector<std::uint32_t> lines_;
  std::vector<std::int64_t> mats_;
  int mat_rank_ = -1;
};

}  // namespace

TetFile read_vtk_legacy(const std::string& path, std::string_view text) {
  return VtkReader(path, text).read();
}

}  // namespace tthex
