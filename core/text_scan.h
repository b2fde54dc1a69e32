// tthex -- the one text scanner of every text format (the readers' low-level
// API): whole-file buffers read by a line cursor (Lines), a token cursor with
// comments (Tokens) or a position cursor (TextCursor, for formats whose
// errors point at a byte offset); every error names the file and the line;
// one number rule for all of them and for the command line (core/parse.h);
// count guards before any allocation sized by a count read from a file; and
// the table from a file's node ids to point indices (TagMap).
#pragma once

#include "core/error.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tthex::text {

// ---- the number rule
// ---------------------------------------------------------

//! What scan_int() / scan_real() found.
enum class Scan { kOk, kMalformed, kOutOfRange, kNotFinite };
//! How a format writes numbers beyond std::from_chars's syntax.
struct NumberSyntax {
  bool plus = false;       //!< a leading '+' (from_chars refuses it)
  bool fortran_d = false;  //!< D or d as the exponent letter
};
//! The whole of tok is one integer (std::from_chars).
Scan scan_int(std::string_view tok, std::int64_t& v, NumberSyntax syn = {});
//! The whole of tok is one real (std::from_chars), finite.
Scan scan_real(std::string_view tok, double& v, NumberSyntax syn = {});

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
void split(std::string_view s, std::vector<std::string_view>& out, bool commas);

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
    std::int64_t v = 0;
    if (scan_int(next_token(), v) != Scan::kOk) bad_number(what);
    pos_ = token_end_;
    return v;
  }
  //! Integer in [lo, hi].
  std::int64_t integer(const char* what, std::int64_t lo, std::int64_t hi);
  //! Finite floating-point token (NaN and inf are refused; a leading '+'
  //! is taken).
  double real(const char* what) {
    double v = 0;
    const Scan r = scan_real(next_token(), v, {.plus = true});
    if (r == Scan::kNotFinite) fail(std::string(what) + " is not finite");
    if (r != Scan::kOk) bad_number(what);
    pos_ = token_end_;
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
  // The token at the cursor (after spaces), its end in token_end_; the
  // cursor itself stays before it.
  std::string_view next_token() {
    skip_space();
    token_end_ = pos_;
    while (token_end_ < text_.size() && !is_space(text_[token_end_]))
      ++token_end_;
    return text_.substr(pos_, token_end_ - pos_);
  }
  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0, token_end_ = 0;
};

//! Maps node tags of a file to point indices: a dense table when tags are
//! compact, otherwise a sorted list.
class TagMap {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;  //!< no such tag
  //! tags[i] is the tag of point i. \throw InvalidInput via cur on a
  //! duplicate or negative tag.
  void build(const std::vector<std::int64_t>& tags, const TextCursor& cur,
             std::size_t err_pos);
  //! Point index of tag, or kNone.
  [[nodiscard]] std::uint32_t find(std::int64_t tag) const {
    if (!sorted_.empty() || dense_.empty()) return find_sorted(tag);
    if (tag < 0 || static_cast<std::uint64_t>(tag) >= dense_.size())
      return kNone;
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

}  // namespace tthex::text
