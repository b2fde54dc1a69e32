// tthex -- VTK XML UnstructuredGrid (.vtu): writes ASCII; reads ASCII, inline
// base64 binary and appended (raw or base64) data, UInt32/UInt64 headers,
// either byte order, and zlib-compressed data when built with zlib.
#include "core/file_io.h"
#include "hexmesh/io/mesh_io.h"
#include "hexmesh/io/mesh_io_detail.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include <zlib.h>

namespace tthex {
namespace {

using io::TextCursor;

constexpr int kVtkTetra = 10;
constexpr int kVtkHexahedron = 12;

// ---- reading: a small XML scanner ---------------------------------------

struct XmlTag {
  std::string_view name;
  std::vector<std::pair<std::string_view, std::string_view>> attrs;
  bool closing = false, self_closing = false;
  std::size_t pos = 0;  // of '<'
  std::size_t end = 0;  // one past '>'
  [[nodiscard]] std::string_view attr(std::string_view k) const {
    for (const auto& [n, v] : attrs)
      if (n == k) return v;
    return {};
  }
  [[nodiscard]] bool has(std::string_view k) const {
    for (const auto& [n, v] : attrs)
      if (n == k) return true;
    return false;
  }
};

class XmlScanner {
 public:
  explicit XmlScanner(TextCursor& cur) : cur_(cur), t_(cur.text()) {}
  //! Next tag at or after pos; false at the end of the text.
  bool next(XmlTag& tag) {
    std::size_t p = pos_;
    for (;;) {
      p = t_.find('<', p);
      if (p == std::string_view::npos) return false;
      if (t_.compare(p, 4, "<!--") == 0) {
        p = close(p, "-->");
      } else if (t_.compare(p, 2, "<?") == 0) {
        p = close(p, "?>");
      } else if (t_.compare(p, 2, "<!") == 0) {
        p = close(p, ">");
      } else {
        break;
      }
    }
    tag = XmlTag();
    tag.pos = p;
    std::size_t i = p + 1;
    if (i < t_.size() && t_[i] == '/') {
      tag.closing = true;
      ++i;
    }
    const std::size_t nb = i;
    while (i < t_.size() && name_char(t_[i])) ++i;
    tag.name = t_.substr(nb, i - nb);
    if (tag.name.empty()) cur_.fail_at(p, "malformed XML tag");
    for (;;) {
      while (i < t_.size() && TextCursor::is_space(t_[i])) ++i;
      if (i >= t_.size()) cur_.fail_at(p, "unterminated XML tag");
      if (t_[i] == '>') {
        ++i;
        break;
      }
      if (t_[i] == '/' && i + 1 < t_.size() && t_[i + 1] == '>') {
        tag.self_closing = true;
        i += 2;
        break;
      }
      const std::size_t ab = i;
      while (i < t_.size() && name_char(t_[i])) ++i;
      const std::string_view an = t_.substr(ab, i - ab);
      while (i < t_.size() && TextCursor::is_space(t_[i])) ++i;
      if (an.empty() || i >= t_.size() || t_[i] != '=')
        cur_.fail_at(
            ab, "malformed XML attribute in <" + std::string(tag.name) + ">");
      ++i;
      while (i < t_.size() && TextCursor::is_space(t_[i])) ++i;
      if (i >= t_.size() || (t_[i] != '"' && t_[i] != '\''))
        cur_.fail_at(ab, "XML attribute value must be quoted");
      const char q = t_[i++];
      const std::size_t vb = i;
      while (i < t_.size() && t_[i] != q) ++i;
      if (i >= t_.size()) cur_.fail_at(ab, "unterminated XML attribute value");
      tag.attrs.emplace_back(an, t_.substr(vb, i - vb));
      ++i;
    }
    tag.end = i;
    pos_ = i;
    return true;
  }
  void set_pos(std::size_t p) { pos_ = p; }

 private:
  static bool name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
           c == ':' || c == '-' || c == '.';
  }
  std::size_t close(std::size_t p, std::string_view end) {
    const std::size_t e = t_.find(end, p + 2);
    if (e == std::string_view::npos)
      cur_.fail_at(p, "unterminated XML comment or declaration");
    return e + end.size();
  }
  TextCursor& cur_;
  std::string_view t_;
  std::size_t pos_ = 0;
};

std::string unescape(std::string_view s) {
  std::string r;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      r += s[i];
      continue;
    }
    const std::size_t e = s.find(';', i);
    if (e == std::string_view::npos) {
      r += s[i];
      continue;
    }
    const std::string_view ent = s.substr(i + 1, e - i - 1);
    if (ent == "amp")
      r += '&';
    else if (ent == "lt")
      r += '<';
    else if (ent == "gt")
      r += '>';
    else if (ent == "quot")
      r += '"';
    else if (ent == "apos")
      r += '\'';
    else if (ent == "#10")
      r += '\n';
    else
      r += std::string(s.substr(i, e - i + 1));
    i = e;
  }
  return r;
}

// ---- reading: data arrays -------------------------------------------------

enum class VType { kI8, kU8, kI16, kU16, kI32, kU32, kI64, kU64, kF32, kF64 };

std::size_t vsize(VType t) {
  switch (t) {
    case VType::kI8:
    case VType::kU8:
      return 1;
    case VType::kI16:
    case VType::kU16:
      return 2;
    case VType::kI32:
    case VType::kU32:
    case VType::kF32:
      return 4;
    default:
      return 8;
  }
}

struct DataArray {
  std::string name;
  VType type = VType::kF64;
  int components = 1;
  enum class Format { kAscii, kBinary, kAppended } format = Format::kAscii;
  std::size_t offset = 0;          // appended
  std::size_t begin = 0, end = 0;  // content (ascii, binary)
  std::size_t pos = 0;             // of the tag, for errors
};

// Bytes from raw appended data or a base64 stream (whitespace skipped,
// '=' padding allowed between separately encoded blocks).
class ByteSource {
 public:
  ByteSource(std::string_view t, std::size_t pos, std::size_t end, bool b64)
      : t_(t), pos_(pos), end_(end), b64_(b64) {}
  //! Upper bound on the bytes left.
  [[nodiscard]] std::size_t left() const {
    const std::size_t n = end_ > pos_ ? end_ - pos_ : 0;
    return b64_ ? n / 4 * 3 + 3 + (have_ - used_) : n;
  }
  bool read(unsigned char* out, std::size_t n) {
    if (!b64_) {
      if (end_ - pos_ < n) return false;
      std::memcpy(out, t_.data() + pos_, n);
      pos_ += n;
      return true;
    }
    while (n > 0) {
      if (used_ == have_ && !quartet()) return false;
      const std::size_t k = std::min(n, have_ - used_);
      std::memcpy(out, buf_ + used_, k);
      used_ += k;
      out += k;
      n -= k;
    }
    return true;
  }

 private:
  static int val(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  }
  bool quartet() {
    int v[4];
    int k = 0, pad = 0;
    while (k < 4) {
      if (pos_ >= end_) return false;
      const char c = t_[pos_++];
      if (TextCursor::is_space(c)) continue;
      if (c == '=') {
        v[k++] = 0;
        ++pad;
        continue;
      }
      if (pad) return false;  // data after padding inside a quartet
      v[k] = val(c);
      if (v[k] < 0) return false;
      ++k;
    }
    if (pad > 2) return false;
    const std::uint32_t x = (static_cast<std::uint32_t>(v[0]) << 18) |
                            (static_cast<std::uint32_t>(v[1]) << 12) |
                            (static_cast<std::uint32_t>(v[2]) << 6) |
                            static_cast<std::uint32_t>(v[3]);
    buf_[0] = static_cast<unsigned char>(x >> 16);
    buf_[1] = static_cast<unsigned char>(x >> 8);
    buf_[2] = static_cast<unsigned char>(x);
    have_ = static_cast<std::size_t>(3 - pad);
    used_ = 0;
    return true;
  }
  std::string_view t_;
  std::size_t pos_, end_;
  bool b64_;
  unsigned char buf_[3] = {0, 0, 0};
  std::size_t have_ = 0, used_ = 0;
};

class VtuReader {
 public:
  VtuReader(const std::string& path, std::string_view text)
      : cur_(text, path), t_(text) {}

  MeshContents read() {
    scan();
    return build();
  }

 private:
  // -- XML structure
  void scan() {
    XmlScanner xs(cur_);
    XmlTag tag;
    std::vector<std::string_view> stack;
    bool seen_file = false;
    while (xs.next(tag)) {
      if (tag.closing) {
        if (stack.empty() || stack.back() != tag.name)
          cur_.fail_at(tag.pos, "unexpected </" + std::string(tag.name) + ">");
        stack.pop_back();
        continue;
      }
      const std::string_view parent = stack.empty() ? "" : stack.back();
      if (!seen_file) {
        if (tag.name != "VTKFile")
          cur_.fail_at(tag.pos, "not a VTK XML file (no <VTKFile>)");
        vtk_file(tag);
        seen_file = true;
      } else if (tag.name == "Piece" && parent == "UnstructuredGrid") {
        piece(tag);
      } else if (tag.name == "DataArray") {
        data_array(tag, parent);
        if (!tag.self_closing) {
          // content runs to the next '<'
          const std::size_t e = t_.find('<', tag.end);
          if (e == std::string_view::npos)
            cur_.fail_at(tag.pos, "unterminated <DataArray>");
          arrays_.back().second.end = e;
          xs.set_pos(e);
        }
      } else if (tag.name == "AppendedData") {
        const std::string_view enc = tag.attr("encoding");
        appended_b64_ = enc != "raw";
        if (enc != "raw" && enc != "base64")
          cur_.fail_at(tag.pos, "unknown AppendedData encoding '" +
                                    std::string(enc) + "'");
        const std::size_t u = t_.find('_', tag.end);
        if (u == std::string_view::npos)
          cur_.fail_at(tag.pos, "AppendedData without its '_' marker");
        appended_ = u + 1;
        break;  // the rest is data
      }
      if (!tag.self_closing) stack.push_back(tag.name);
    }
    if (!seen_file) cur_.fail_at(0, "not a VTK XML file (no <VTKFile>)");
    if (!appended_ && !stack.empty())
      cur_.fail_at(t_.size(), "unexpected end of file inside <" +
                                  std::string(stack.back()) + ">");
    if (!have_piece_)
      cur_.fail_at(t_.size(), "no <Piece> in <UnstructuredGrid>");
  }

  void vtk_file(const XmlTag& tag) {
    if (tag.attr("type") != "UnstructuredGrid")
      cur_.fail_at(tag.pos, "VTK XML type '" + std::string(tag.attr("type")) +
                                "' is not UnstructuredGrid");
    const std::string_view bo = tag.attr("byte_order");
    swap_ = bo == "BigEndian";
    if (!bo.empty() && bo != "BigEndian" && bo != "LittleEndian")
      cur_.fail_at(tag.pos, "unknown byte_order '" + std::string(bo) + "'");
    const std::string_view ht = tag.attr("header_type");
    if (ht == "UInt64")
      header_size_ = 8;
    else if (ht.empty() || ht == "UInt32")
      header_size_ = 4;
    else
      cur_.fail_at(tag.pos, "unknown header_type '" + std::string(ht) + "'");
    compressor_ = tag.attr("compressor");
    if (!compressor_.empty() && compressor_ != "vtkZLibDataCompressor")
      cur_.fail_at(tag.pos,
                   "unsupported compressor '" + std::string(compressor_) + "'");
  }

  std::size_t count_attr(const XmlTag& tag, std::string_view k) {
    const std::string_view v = tag.attr(k);
    std::size_t n = 0;
    auto r = std::from_chars(v.data(), v.data() + v.size(), n);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
      cur_.fail_at(tag.pos, "bad " + std::string(k) + "=\"" +
                                std::string(v.substr(0, 40)) + "\"");
    return n;
  }

  void piece(const XmlTag& tag) {
    if (have_piece_)
      cur_.fail_at(tag.pos, "more than one <Piece> is not supported");
    have_piece_ = true;
    np_ = count_attr(tag, "NumberOfPoints");
    nc_ = count_attr(tag, "NumberOfCells");
    // every point and cell takes at least one byte in any encoding
    const std::size_t bound = t_.size() * (compressor_.empty() ? 1 : 1100);
    if (np_ > bound || nc_ > bound)
      cur_.fail_at(tag.pos,
                   "NumberOfPoints/NumberOfCells exceed what the "
                   "file can hold");
  }

  void data_array(const XmlTag& tag, std::string_view parent) {
    DataArray a;
    a.pos = tag.pos;
    a.name = unescape(tag.attr("Name"));
    const std::string_view ty = tag.attr("type");
    static const std::pair<std::string_view, VType> kTypes[] = {
        {"Int8", VType::kI8},     {"UInt8", VType::kU8},
        {"Int16", VType::kI16},   {"UInt16", VType::kU16},
        {"Int32", VType::kI32},   {"UInt32", VType::kU32},
        {"Int64", VType::kI64},   {"UInt64", VType::kU64},
        {"Float32", VType::kF32}, {"Float64", VType::kF64},
        {"Char", VType::kI8},     {"UChar", VType::kU8},
        {"Short", VType::kI16},   {"UShort", VType::kU16},
        {"Int", VType::kI32},     {"UInt", VType::kU32},
        {"Long", VType::kI64},    {"ULong", VType::kU64},
        {"Float", VType::kF32},   {"Double", VType::kF64},
        {"IdType", VType::kI64}};
    bool known = false;
    for (const auto& [n, v] : kTypes)
      if (ty == n) {
        a.type = v;
        known = true;
      }
    if (!known && ty != "String" && ty != "Bit")
      cur_.fail_at(tag.pos, "unknown DataArray type '" +
                                std::string(ty.substr(0, 40)) + "'");
    if (tag.has("NumberOfComponents")) {
      const std::size_t c = count_attr(tag, "NumberOfComponents");
      if (c < 1 || c > 1024) cur_.fail_at(tag.pos, "bad NumberOfComponents");
      a.components = static_cast<int>(c);
    }
    const std::string_view f = tag.attr("format");
    if (f == "ascii") {
      a.format = DataArray::Format::kAscii;
    } else if (f == "binary") {
      a.format = DataArray::Format::kBinary;
    } else if (f == "appended") {
      a.format = DataArray::Format::kAppended;
      a.offset = count_attr(tag, "offset");
    } else {
      cur_.fail_at(tag.pos, "unknown DataArray format '" +
                                std::string(f.substr(0, 40)) + "'");
    }
    a.begin = a.end = tag.end;
    if (!known) a.name = "\x01ignored";  // strings, bits: never read
    arrays_.emplace_back(std::string(parent), a);
  }

  const DataArray* find(std::string_view parent, std::string_view name,
                        bool first_if_unnamed = false) const {
    for (const auto& [p, a] : arrays_)
      if (p == parent && (a.name == name || first_if_unnamed)) return &a;
    return nullptr;
  }

  // -- values
  // Calls prepare() once the array is known to hold count values, then
  // f(i, v) for each value, v int64 or double.
  template <class P, class F>
  void values(const DataArray& a, std::size_t count, P&& prepare, F&& f) {
    if (a.format == DataArray::Format::kAscii) {
      if (count > (a.end - a.begin + 1) / 2)
        cur_.fail_at(a.pos, "DataArray '" + a.name + "' has fewer than " +
                                std::to_string(count) + " values");
      prepare();
      TextCursor c(t_.substr(0, a.end), cur_.file());
      c.set_pos(a.begin);
      const bool fl = a.type == VType::kF32 || a.type == VType::kF64;
      for (std::size_t i = 0; i < count; ++i) {
        if (c.at_end())
          cur_.fail_at(a.pos, "DataArray '" + a.name + "' has " +
                                  std::to_string(i) + " values, " +
                                  std::to_string(count) + " expected");
        if (fl)
          f(i, c.real("number"));
        else
          f(i, c.integer("integer"));
      }
      if (!c.at_end())
        cur_.fail_at(a.pos, "DataArray '" + a.name + "' has more than " +
                                std::to_string(count) + " values");
      return;
    }
    std::vector<unsigned char> bytes = binary(a, count * vsize(a.type));
    prepare();
    const unsigned char* p = bytes.data();
    switch (a.type) {
      case VType::kI8:
        return each<std::int8_t>(p, count, f);
      case VType::kU8:
        return each<std::uint8_t>(p, count, f);
      case VType::kI16:
        return each<std::int16_t>(p, count, f);
      case VType::kU16:
        return each<std::uint16_t>(p, count, f);
      case VType::kI32:
        return each<std::int32_t>(p, count, f);
      case VType::kU32:
        return each<std::uint32_t>(p, count, f);
      case VType::kI64:
        return each<std::int64_t>(p, count, f);
      case VType::kU64:
        return each<std::uint64_t>(p, count, f);
      case VType::kF32:
        return each<float>(p, count, f);
      case VType::kF64:
        return each<double>(p, count, f);
    }
  }

  template <class T, class F>
  void each(const unsigned char* p, std::size_t count, F& f) {
    for (std::size_t i = 0; i < count; ++i) {
      unsigned char b[sizeof(T)];
      std::memcpy(b, p + i * sizeof(T), sizeof(T));
      if (swap_) std::reverse(b, b + sizeof(T));
      T v;
      std::memcpy(&v, b, sizeof(T));
      if constexpr (std::is_floating_point_v<T>)
        f(i, static_cast<double>(v));
      else if constexpr (std::is_same_v<T, std::uint64_t>)
        f(i, v > static_cast<std::uint64_t>(
                     std::numeric_limits<std::int64_t>::max())
                 ? std::int64_t(-1)
                 : static_cast<std::int64_t>(v));
      else
        f(i, static_cast<std::int64_t>(v));
    }
  }

  template <class V>
  std::int64_t as_int(V v, const DataArray& a) {
    if constexpr (std::is_floating_point_v<V>) {
      if (!(v >= -9.0e18 && v <= 9.0e18) || v != std::floor(v))
        cur_.fail_at(a.pos, "DataArray '" + a.name + "' holds a non-integer");
      return static_cast<std::int64_t>(v);
    } else {
      return v;
    }
  }

  std::uint64_t header_word(ByteSource& src, const DataArray& a) {
    unsigned char b[8];
    if (!src.read(b, header_size_))
      cur_.fail_at(a.pos,
                   "DataArray '" + a.name + "': truncated binary header");
    if (swap_) std::reverse(b, b + header_size_);
    if (header_size_ == 4) {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    std::uint64_t v;
    std::memcpy(&v, b, 8);
    return v;
  }

  std::vector<unsigned char> binary(const DataArray& a, std::size_t nbytes) {
    std::size_t begin = a.begin, end = a.end;
    bool b64 = true;
    if (a.format == DataArray::Format::kAppended) {
      if (!appended_)
        cur_.fail_at(a.pos, "DataArray '" + a.name +
                                "' is appended but there is no <AppendedData>");
      begin = appended_ + a.offset;
      end = t_.size();
      b64 = appended_b64_;
      if (begin > end)
        cur_.fail_at(a.pos, "DataArray '" + a.name + "': offset past the end");
    }
    ByteSource src(t_, begin, end, b64);
    auto bad = [&](const std::string& what) {
      cur_.fail_at(a.pos, "DataArray '" + a.name + "': " + what);
    };
    std::vector<unsigned char> out;
    if (compressor_.empty()) {
      const std::uint64_t n = header_word(src, a);
      if (n != nbytes)
        bad("holds " + std::to_string(n) + " bytes, " + std::to_string(nbytes) +
            " expected");
      if (n > src.left()) bad("truncated binary data");
      out.resize(nbytes);
      if (!src.read(out.data(), nbytes))
        bad("truncated or corrupt binary data");
      return out;
    }
    const std::uint64_t nb = header_word(src, a);
    const std::uint64_t bs = header_word(src, a);
    const std::uint64_t last = header_word(src, a);
    if (nb > src.left() / header_size_) bad("bad compression header");
    std::vector<std::uint64_t> cs(static_cast<std::size_t>(nb));
    std::uint64_t csum = 0;
    for (auto& c : cs) {
      c = header_word(src, a);
      csum += c;
      if (c > src.left()) bad("truncated compressed data");
    }
    if (csum > src.left()) bad("truncated compressed data");
    if (bs > (std::uint64_t(1) << 40)) bad("bad compression header");
    const std::uint64_t total =
        nb == 0 ? 0 : (nb - 1) * bs + (last ? last : bs);
    // zlib cannot expand more than about 1032:1
    if (total > 1100 * csum + 1024) bad("bad compression header");
    if (total != nbytes)
      bad("holds " + std::to_string(total) + " bytes, " +
          std::to_string(nbytes) + " expected");
    out.resize(nbytes);
    std::vector<unsigned char> comp;
    std::size_t at = 0;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      if (cs[k] > src.left()) bad("truncated compressed data");
      comp.resize(static_cast<std::size_t>(cs[k]));
      if (!src.read(comp.data(), comp.size())) bad("truncated compressed data");
      const std::uint64_t want = (k + 1 == cs.size() && last) ? last : bs;
      if (want > nbytes - at) bad("bad compression header");
      uLongf got = static_cast<uLongf>(want);
      if (uncompress(out.data() + at, &got, comp.data(),
                     static_cast<uLong>(comp.size())) != Z_OK ||
          got != want)
        bad("corrupt zlib data");
      at += static_cast<std::size_t>(want);
    }
    return out;
  }

  // -- assembling the mesh
  MeshContents build() {
    MeshContents out;
    build_points(out);
    if (nc_ == 0) return out;
    const DataArray* con = find("Cells", "connectivity");
    const DataArray* off = find("Cells", "offsets");
    const DataArray* typ = find("Cells", "types");
    if (!con || !off || !typ)
      cur_.fail_at(0, "<Cells> needs connectivity, offsets and types");
    const std::vector<std::int64_t> offsets = cell_offsets(*off);
    const std::vector<std::uint32_t> conn =
        connectivity(*con, static_cast<std::size_t>(offsets.back()));
    const std::vector<std::uint8_t> types = cell_types(*typ);
    const std::vector<int> mat = cell_materials();
    std::vector<std::uint32_t> hex_of_cell(nc_, MeshContents::kNoPoint);
    for (std::size_t c = 0; c < nc_; ++c) {
      const std::size_t b = c ? static_cast<std::size_t>(offsets[c - 1]) : 0;
      const std::size_t e = static_cast<std::size_t>(offsets[c]);
      if (types[c] == kVtkHexahedron || types[c] == kVtkTetra) {
        const std::size_t k = types[c] == kVtkHexahedron ? 8 : 4;
        if (e - b != k)
          cur_.fail_at(off->pos, "cell " + std::to_string(c + 1) + " of type " +
                                     std::to_string(types[c]) + " has " +
                                     std::to_string(e - b) + " nodes");
        if (k == 8) {
          hex_of_cell[c] = static_cast<std::uint32_t>(out.hexes.size());
          auto& q = out.hexes.emplace_back();
          std::copy(conn.begin() + static_cast<std::ptrdiff_t>(b),
                    conn.begin() + static_cast<std::ptrdiff_t>(e), q.begin());
          out.hex_materials.push_back(mat[c]);
        } else {
          auto& q = out.tets.emplace_back();
          std::copy(conn.begin() + static_cast<std::ptrdiff_t>(b),
                    conn.begin() + static_cast<std::ptrdiff_t>(e), q.begin());
          out.tet_materials.push_back(mat[c]);
        }
      } else {
        ++out.skipped_elements;
      }
    }
    if (const DataArray* st = find("CellData", io::kVtuSlotArray))
      slot_table(*st, hex_of_cell, out);
    return out;
  }

  // build()'s steps, in its order: the points and node ids; the cells'
  // offsets, connectivity, types and materials.
  void build_points(MeshContents& out) {
    const DataArray* pts = find("Points", "", true);
    if (np_ > 0 && !pts) cur_.fail_at(0, "no <Points> DataArray");
    if (pts) {
      if (pts->components != 3)
        cur_.fail_at(pts->pos, "Points must have 3 components");
      values(
          *pts, 3 * np_, [&] { out.points.resize(np_); },
          [&](std::size_t i, auto v) {
            const double d = static_cast<double>(v);
            if (!std::isfinite(d))
              cur_.fail_at(pts->pos, "point " + std::to_string(i / 3) +
                                         " has a non-finite coordinate");
            out.points[i / 3][static_cast<int>(i % 3)] = d;
          });
    }
    if (const DataArray* ids = find("PointData", "node_id")) {
      values(
          *ids, np_, [&] { out.node_ids.resize(np_); },
          [&](std::size_t i, auto v) { out.node_ids[i] = as_int(v, *ids); });
      file_ids_ = out.node_ids;
      // node_id holds the file's 1-based ids; files that tthex wrote before
      // held 0-based ones, told apart by a 0 (no 1-based file has one)
      if (std::find(out.node_ids.begin(), out.node_ids.end(), 0) !=
          out.node_ids.end())
        out.warnings.push_back(
            "point data node_id starts at 0: read as 0-based ids "
            "(a file written by an older tthex)");
      else
        for (auto& v : out.node_ids) v -= 1;
    }
  }

  std::vector<std::int64_t> cell_offsets(const DataArray& off) {
    std::vector<std::int64_t> offsets;
    std::int64_t prev = 0;
    values(
        off, nc_, [&] { offsets.resize(nc_); },
        [&](std::size_t i, auto v) {
          const std::int64_t o = as_int(v, off);
          if (o < prev)
            cur_.fail_at(off.pos,
                         "offsets decrease at cell " + std::to_string(i + 1));
          offsets[i] = prev = o;
        });
    return offsets;
  }

  std::vector<std::uint32_t> connectivity(const DataArray& con,
                                          std::size_t nconn) {
    std::vector<std::uint32_t> conn;
    values(
        con, nconn, [&] { conn.resize(nconn); },
        [&](std::size_t i, auto v) {
          const std::int64_t x = as_int(v, con);
          if (x < 0 || static_cast<std::uint64_t>(x) >= np_)
            cur_.fail_at(con.pos, "connectivity names missing point " +
                                      std::to_string(x));
          conn[i] = static_cast<std::uint32_t>(x);
        });
    return conn;
  }

  std::vector<std::uint8_t> cell_types(const DataArray& typ) {
    std::vector<std::uint8_t> types;
    values(
        typ, nc_, [&] { types.resize(nc_); },
        [&](std::size_t i, auto v) {
          const std::int64_t x = as_int(v, typ);
          types[i] = (x < 0 || x > 255) ? 0 : static_cast<std::uint8_t>(x);
        });
    return types;
  }

  // from the first material array found (0 without one)
  std::vector<int> cell_materials() {
    std::vector<int> mat(nc_, 0);
    for (const char* n : {"material", "mat", "gmsh:physical", "MaterialIds",
                          "CellEntityIds", "medit:ref"})
      if (const DataArray* m = find("CellData", n)) {
        values(
            *m, nc_, [] {},
            [&](std::size_t i, auto v) {
              const double d = static_cast<double>(v);
              if (!(d >= std::numeric_limits<int>::min() &&
                    d <= std::numeric_limits<int>::max()))
                cur_.fail_at(m->pos, "material of cell " +
                                         std::to_string(i + 1) +
                                         " out of range");
              mat[i] = static_cast<int>(v);
            });
        break;
      }
    return mat;
  }

  // The transition elements' slot table (docs/formats.md): 18 node_id
  // values per cell, 0 for an empty slot; only hexes may have any.
  void slot_table(const DataArray& a,
                  const std::vector<std::uint32_t>& hex_of_cell,
                  MeshContents& out) {
    const std::string what = std::string("cell data ") + io::kVtuSlotArray;
    if (a.components != 18)
      cur_.fail_at(a.pos, what + " has " + std::to_string(a.components) +
                              " components, 18 expected (slots 8-25)");
    if (file_ids_.empty())
      cur_.fail_at(
          a.pos, what + " names nodes by point data node_id, which is missing");
    io::TagMap ids;
    ids.build(file_ids_, cur_, a.pos);
    std::vector<std::int64_t> raw;
    values(
        a, 18 * nc_, [&] { raw.resize(18 * nc_); },
        [&](std::size_t i, auto v) { raw[i] = as_int(v, a); });
    auto bad = [&](std::size_t c, std::size_t k, const std::string& why) {
      cur_.fail_at(a.pos, what + ": cell " + std::to_string(c + 1) + ", slot " +
                              std::to_string(k + 8) + ": " + why);
    };
    for (std::size_t c = 0; c < nc_; ++c) {
      std::array<std::uint32_t, 18> e;
      bool any = false;
      for (std::size_t k = 0; k < 18; ++k) {
        const std::int64_t v = raw[18 * c + k];
        e[k] = MeshContents::kNoPoint;
        if (v == 0) continue;
        if (hex_of_cell[c] == MeshContents::kNoPoint)
          bad(c, k, "the cell is no hexahedron");
        if (v < 0) bad(c, k, "node_id " + std::to_string(v) + " out of range");
        e[k] = ids.find(v);
        if (e[k] == MeshContents::kNoPoint)
          bad(c, k, "node_id " + std::to_string(v) + " is no point's node_id");
        any = true;
      }
      if (!any) continue;
      const std::string err = io::check_slot_row(out.hexes[hex_of_cell[c]], e);
      if (!err.empty())
        cur_.fail_at(a.pos,
                     what + ": cell " + std::to_string(c + 1) + ": " + err);
      out.extra.emplace_back(hex_of_cell[c], e);
    }
  }

  TextCursor cur_;
  std::string_view t_;
  bool swap_ = false;
  std::size_t header_size_ = 4;
  std::string_view compressor_;
  bool have_piece_ = false;
  std::size_t np_ = 0, nc_ = 0;
  std::size_t appended_ = 0;
  bool appended_b64_ = true;
  std::vector<std::pair<std::string, DataArray>> arrays_;
  std::vector<std::int64_t> file_ids_;  // node_id as written
};

}  // namespace

namespace io {

MeshContents read_vtu(const std::string& path, std::string_view text) {
  return VtuReader(path, text).read();
}

}  // namespace io
}  // namespace tthex
