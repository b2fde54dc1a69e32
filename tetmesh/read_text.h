// tthex -- text scanning for the tet-mesh readers (not installed API): a
// line cursor and a token cursor that name file and line in every error,
// strict number parsing (Fortran D exponents, no NaN/inf, no overflow), and
// the node-id table that turns a file's node ids into point indices.
#pragma once

#include "core/error.h"
#include "tetmesh/tet_io.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace tthex::tetio {

//! Throws InvalidInput "<file>: line N: <what>".
[[noreturn]] void fail_line(const std::string& file, std::size_t line,
                            const std::string& what);

//! A token made printable for an error message (at most 40 characters).
std::string printable(std::string_view t);

//! Walks a whole-file buffer line by line (LF or CRLF).
class Lines {
 public:
  Lines(std::string_view text, const std::string& file)
      : text_(text), file_(file) {}
  //! Moves to the next line; false at the end of the file.
  bool next();
  //! The current line without its CR/LF.
  [[nodiscard]] std::string_view line() const { return line_; }
  //! 1-based number of the current line (0 before the first next()).
  [[nodiscard]] std::size_t number() const { return number_; }
  //! Moves to the next line or fails with "unexpected end of file, expected
  //! <what>".
  void require_next(const char* what);
  [[noreturn]] void fail(const std::string& what) const {
    fail_line(file_, number_, what);
  }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::size_t bytes_left() const { return text_.size() - pos_; }
  [[nodiscard]] bool at_end() const { return pos_ >= text_.size(); }
  //! Position bookkeeping, for readers that back up one line.
  struct Mark {
    std::size_t pos, number;
    std::string_view line;
  };
  [[nodiscard]] Mark mark() const { return {pos_, number_, line_}; }
  void reset(const Mark& m) {
    pos_ = m.pos;
    number_ = m.number;
    line_ = m.line;
  }

 private:
  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0, number_ = 0;
  std::string_view line_;
};

//! Splits s at any character of seps (runs of blanks count as one separator;
//! with commas, an empty field between two commas is kept as "").
void split(std::string_view s, std::vector<std::string_view>& out,
           bool commas);

//! Trims blanks and CR.
std::string_view trim(std::string_view s);

//! Upper-case copy.
std::string upper(std::string_view s);

//! Parses an integer; the error names what, the token, file and line.
std::int64_t to_int(std::string_view tok, const char* what,
                    const std::string& file, std::size_t line);
//! Parses a finite real; accepts D/d as the exponent letter (Fortran).
double to_real(std::string_view tok, const char* what, const std::string& file,
               std::size_t line);

//! Reads whitespace-separated tokens, skipping comments that start with
//! `comment` (0 = none) and run to the end of the line.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& file, char comment)
      : text_(text), file_(file), comment_(comment) {}
  //! Next token, or "" at the end of the file.
  std::string_view next();
  //! Next token; fails at the end of the file.
  std::string_view require(const char* what);
  std::int64_t integer(const char* what) {
    const std::string_view t = require(what);
    return to_int(t, what, file_, tok_line_);
  }
  std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi);
  double real(const char* what) {
    const std::string_view t = require(what);
    return to_real(t, what, file_, tok_line_);
  }
  //! Line of the last token returned.
  [[nodiscard]] std::size_t line() const { return tok_line_; }
  //! True when the rest of the current line holds no token.
  bool line_done();
  //! Drops the rest of the current line.
  void skip_line();
  [[noreturn]] void fail(const std::string& what) const {
    fail_line(file_, tok_line_, what);
  }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::size_t bytes_left() const { return text_.size() - pos_; }
  //! Fails unless count records of at least min_bytes fit in the rest.
  void check_count(std::int64_t count, std::size_t min_bytes,
                   const char* what) const;

 private:
  void skip_space_and_comments();
  std::string_view text_;
  const std::string& file_;
  char comment_;
  std::size_t pos_ = 0, line_ = 1, tok_line_ = 1;
};

//! Fails (at line) unless count records of min_bytes fit in bytes_left.
void check_count(std::int64_t count, std::size_t min_bytes,
                 std::size_t bytes_left, const char* what,
                 const std::string& file, std::size_t line);

//! The material a set or part name asks for: N for gmsh's "PhysicalVolumeN"
//! (name: the set's) and tthex export's "MAT<N>[_NAME]" (name: NAME);
//! false for any other name.
bool named_material(const std::string& set, int& id, std::string& name);

//! Builds a TetFile: nodes by file id, then tets naming ids.
class Builder {
 public:
  explicit Builder(const std::string& file) : file_(file) {}
  //! \throw InvalidInput on a duplicate or negative id
  void add_node(std::int64_t id, const Point& p, std::size_t line);
  //! Point index of id, or fails "element E names missing node N".
  std::uint32_t node(std::int64_t id, std::int64_t elem, std::size_t line);
  [[nodiscard]] bool has_node(std::int64_t id) const {
    return index_.count(id) != 0;
  }
  void add_tet(std::int64_t id, const std::array<std::uint32_t, 4>& q,
               int material, std::size_t line);
  void add_hex(std::int64_t id, const std::array<std::uint32_t, 8>& q,
               int material, std::size_t line);
  //! Checks the element id (negative or duplicate fails).
  void check_elem_id(std::int64_t id, std::size_t line);
  //! Notes a midside node of a quadratic tet: take() drops it unless a
  //! corner uses it.
  void add_midside(std::int64_t id) { midside_.push_back(id); }
  template <class It>
  void add_midside(It b, It e) {
    midside_.insert(midside_.end(), b, e);
  }
  TetFile& out() { return out_; }
  TetFile take(const char* format);
  void reserve_nodes(std::size_t n) { index_.reserve(n); }

 private:
  const std::string& file_;
  TetFile out_;
  std::unordered_map<std::int64_t, std::uint32_t> index_;
  std::unordered_map<std::int64_t, std::uint32_t> elem_lines_;
  std::vector<std::int64_t> midside_;
};

}  // namespace tthex::tetio
