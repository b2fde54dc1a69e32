// tthex -- internals shared by the mesh readers and writers (not installed
// API): a text cursor that names file and line in its errors, count guards,
// and the per-format entry points that mesh_io.cpp dispatches to.
#pragma once

#include "core/error.h"
#include "hexmesh/io/mesh_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace tthex::io {

//! Reads whitespace-separated tokens from a whole-file buffer. Every failure
//! throws InvalidInput "<file>: line N: <problem>"; the line is counted only
//! when an error is reported.
class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& file)
      : text_(text), file_(file) {}

  //! Line (1-based) of byte offset pos.
  [[nodiscard]] std::size_t line_of(std::size_t pos) const;
  //! Throws InvalidInput at the current position.
  [[noreturn]] void fail(const std::string& what) const { fail_at(pos_, what); }
  [[noreturn]] void fail_at(std::size_t pos, const std::string& what) const;

  //! Skips spaces, tabs, CR and LF.
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }
  //! Skips spaces and tabs (and CR) but not LF.
  void skip_blank() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r'))
      ++pos_;
  }
  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= text_.size();
  }
  //! Next token; fails with "unexpected end of file, expected <what>".
  std::string_view token(const char* what);
  //! Next token without consuming it ("" at the end).
  std::string_view peek();
  //! Fails unless the next token is exactly tok.
  void expect(std::string_view tok);

  //! Integer token. \throw InvalidInput if not an integer.
  std::int64_t integer(const char* what) {
    skip_space();
    std::int64_t v = 0;
    const char* b = text_.data() + pos_;
    const char* e = text_.data() + text_.size();
    auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr)))
      bad_number(what);
    pos_ += static_cast<std::size_t>(r.ptr - b);
    return v;
  }
  //! Integer in [lo, hi].
  std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi);
  //! Finite floating-point token (NaN and inf are refused).
  double real(const char* what) {
    skip_space();
    double v = 0;
    const char* b = text_.data() + pos_;
    const char* e = text_.data() + text_.size();
    if (b < e && *b == '+') ++b;  // from_chars refuses a leading '+'
    auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr)))
      bad_number(what);
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    pos_ = static_cast<std::size_t>(r.ptr - text_.data());
    return v;
  }
  //! Rest of the current line (without CR/LF); moves to the next line.
  std::string_view rest_of_line();
  //! Moves past the next LF.
  void skip_line();

  //! Fails unless count items of at least min_bytes each fit in the rest of
  //! the file (guards every allocation sized by a count from the file).
  void check_count(std::int64_t count, std::size_t min_bytes,
                   const char* what) const;

  [[nodiscard]] std::size_t pos() const { return pos_; }
  void set_pos(std::size_t p) { pos_ = p; }
  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] const std::string& file() const { return file_; }

  static bool is_space(char c) {
    return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' ||
           c == '\v';
  }

 private:
  [[noreturn]] void bad_number(const char* what);
  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

//! Maps node tags of a file to point indices: a dense table when tags are
//! compact, otherwise a sorted list.
class TagMap {
 public:
  //! tags[i] is the tag of point i. \throw InvalidInput via cur on a
  //! duplicate or negative tag.
  void build(const std::vector<std::int64_t>& tags, const TextCursor& cur,
             std::size_t err_pos);
  //! Point index of tag, or MeshContents::kNoPoint.
  [[nodiscard]] std::uint32_t find(std::int64_t tag) const {
    if (!sorted_.empty() || dense_.empty()) return find_sorted(tag);
    if (tag < 0 || static_cast<std::uint64_t>(tag) >= dense_.size())
      return MeshContents::kNoPoint;
    return dense_[static_cast<std::size_t>(tag)];
  }

 private:
  [[nodiscard]] std::uint32_t find_sorted(std::int64_t tag) const;
  std::vector<std::uint32_t> dense_;
  std::vector<std::pair<std::int64_t, std::uint32_t>> sorted_;
};

//! Largest node id for which read_mesh keeps ids (placeholders are dead
//! nodes): 8 * nodes + 2^20.
inline std::int64_t max_kept_node_id(std::size_t nodes) {
  return 8 * static_cast<std::int64_t>(nodes) + (1 << 20);
}

// per-format entry points
MeshContents read_msh(const std::string& path, std::string_view text);
MeshContents read_vtu(const std::string& path, std::string_view text);
MeshContents read_tth(const std::string& path, std::string_view text);
void write_msh_tets(const TetMesh& m, const std::string& path);
void write_vtu_tets(const TetMesh& m, const std::string& path);

}  // namespace tthex::io
