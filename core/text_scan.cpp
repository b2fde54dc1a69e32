// tthex -- the one text scanner (core/text_scan.h).
#include "core/text_scan.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tthex::text {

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
  while (!s.empty() &&
         (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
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

namespace {

std::string_view without_plus(std::string_view t, NumberSyntax syn) {
  if (syn.plus && !t.empty() && t.front() == '+') t.remove_prefix(1);
  return t;
}

}  // namespace

Scan scan_int(std::string_view tok, std::int64_t& v, NumberSyntax syn) {
  const std::string_view t = without_plus(tok, syn);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) return Scan::kOutOfRange;
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    return Scan::kMalformed;
  return Scan::kOk;
}

Scan scan_real(std::string_view tok, double& v, NumberSyntax syn) {
  std::string_view t = without_plus(tok, syn);
  std::string fortran;  // D exponents as E, for from_chars
  if (syn.fortran_d && t.find_first_of("dD") != std::string_view::npos) {
    fortran.assign(t);
    for (char& c : fortran)
      if (c == 'D' || c == 'd') c = 'E';
    t = fortran;
  }
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) return Scan::kOutOfRange;
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    return Scan::kMalformed;
  return std::isfinite(v) ? Scan::kOk : Scan::kNotFinite;
}

std::int64_t to_int(std::string_view tok, const char* what,
                    const std::string& file, std::size_t line) {
  std::int64_t v = 0;
  const Scan s = scan_int(tok, v, {.plus = true});
  if (s == Scan::kOk) return v;
  if (s == Scan::kOutOfRange)
    fail_line(file, line,
              std::string(what) + " '" + printable(tok) + "' is out of range");
  // integers written as reals ("10.0", "1.0e+01"), as TetGen attributes
  // and some exporters do, are accepted when integral
  double d = 0;
  if (scan_real(tok, d, {.plus = true, .fortran_d = true}) == Scan::kOk &&
      d == std::floor(d) && std::fabs(d) < 9.0e15 &&
      tok.find_first_of(".eEdD") != std::string_view::npos)
    return static_cast<std::int64_t>(d);
  fail_line(
      file, line,
      std::string("expected ") + what + ", found '" + printable(tok) + "'");
}

double to_real(std::string_view tok, const char* what, const std::string& file,
               std::size_t line) {
  double v = 0;
  switch (scan_real(tok, v, {.plus = true, .fortran_d = true})) {
    case Scan::kOk:
      return v;
    case Scan::kOutOfRange:
      fail_line(
          file, line,
          std::string(what) + " '" + printable(tok) + "' is out of range");
    case Scan::kNotFinite:
      fail_line(file, line,
                std::string(what) + " '" + printable(tok) + "' is not finite");
    case Scan::kMalformed:
      break;
  }
  fail_line(
      file, line,
      std::string("expected ") + what + ", found '" + printable(tok) + "'");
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
  if (t.empty()) fail(std::string("unexpected end of file, expected ") + what);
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
    fail_line(
        file, line,
        std::string("negative ") + what + " count " + std::to_string(count));
  if (static_cast<std::uint64_t>(count) >
      bytes_left / std::max<std::size_t>(min_bytes, 1) + 1)
    fail_line(file, line,
              std::string(what) + " count " + std::to_string(count) +
                  " exceeds what the file can hold");
}

void Tokens::check_count(std::int64_t count, std::size_t min_bytes,
                         const char* what) const {
  text::check_count(count, min_bytes, bytes_left(), what, file_, tok_line_);
}

std::size_t TextCursor::line_of(std::size_t pos) const {
  pos = std::min(pos, text_.size());
  return 1 + static_cast<std::size_t>(std::count(
                 text_.begin(),
                 text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

void TextCursor::fail_at(std::size_t pos, const std::string& what) const {
  throw InvalidInput(file_ + ": line " + std::to_string(line_of(pos)) + ": " +
                     what);
}

std::string_view TextCursor::token(const char* what) {
  skip_space();
  if (pos_ >= text_.size())
    fail(std::string("unexpected end of file, expected ") + what);
  const std::size_t b = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(b, pos_ - b);
}

std::string_view TextCursor::peek() {
  skip_space();
  std::size_t e = pos_;
  while (e < text_.size() && !is_space(text_[e])) ++e;
  return text_.substr(pos_, e - pos_);
}

void TextCursor::expect(std::string_view tok) {
  const std::size_t at = (skip_space(), pos_);
  if (pos_ >= text_.size())
    fail("unexpected end of file, expected '" + std::string(tok) + "'");
  const std::string_view t = token("");
  if (t != tok)
    fail_at(at, "expected '" + std::string(tok) + "', found '" + printable(t) +
                    "'");
}

void TextCursor::bad_number(const char* what) {
  if (pos_ >= text_.size())
    fail(std::string("unexpected end of file, expected ") + what);
  const std::size_t at = pos_;
  const std::string_view t = token(what);
  fail_at(at,
          std::string("expected ") + what + ", found '" + printable(t) + "'");
}

std::int64_t TextCursor::integer(const char* what, std::int64_t lo,
                                 std::int64_t hi) {
  skip_space();
  const std::size_t at = pos_;
  const std::int64_t v = integer(what);
  if (v < lo || v > hi)
    fail_at(at, std::string(what) + " " + std::to_string(v) +
                    " out of range [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
  return v;
}

std::string_view TextCursor::rest_of_line() {
  const std::size_t b = pos_;
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string_view::npos) e = text_.size();
  pos_ = std::min(e + 1, text_.size());
  std::string_view r = text_.substr(b, e - b);
  while (!r.empty() &&
         (r.back() == '\r' || r.back() == ' ' || r.back() == '\t'))
    r.remove_suffix(1);
  while (!r.empty() && (r.front() == ' ' || r.front() == '\t'))
    r.remove_prefix(1);
  return r;
}

void TextCursor::skip_line() {
  const std::size_t e = text_.find('\n', pos_);
  pos_ = e == std::string_view::npos ? text_.size() : e + 1;
}

void TextCursor::check_count(std::int64_t count, std::size_t min_bytes,
                             const char* what) const {
  const std::size_t left = text_.size() - std::min(pos_, text_.size());
  if (count < 0)
    fail(std::string("negative ") + what + " count " + std::to_string(count));
  if (static_cast<std::uint64_t>(count) >
      left / std::max<std::size_t>(min_bytes, 1) + 1)
    fail(std::string(what) + " count " + std::to_string(count) +
         " exceeds what the file can hold");
}

void TagMap::build(const std::vector<std::int64_t>& tags, const TextCursor& cur,
                   std::size_t err_pos) {
  dense_.clear();
  sorted_.clear();
  std::int64_t mx = -1;
  for (std::int64_t t : tags) {
    if (t < 0) cur.fail_at(err_pos, "negative node tag " + std::to_string(t));
    mx = std::max(mx, t);
  }
  if (tags.empty()) return;
  if (mx <= max_kept_node_id(tags.size())) {
    dense_.assign(static_cast<std::size_t>(mx) + 1, kNone);
    for (std::size_t i = 0; i < tags.size(); ++i) {
      auto& d = dense_[static_cast<std::size_t>(tags[i])];
      if (d != kNone)
        cur.fail_at(err_pos, "duplicate node tag " + std::to_string(tags[i]));
      d = static_cast<std::uint32_t>(i);
    }
    return;
  }
  sorted_.reserve(tags.size());
  for (std::size_t i = 0; i < tags.size(); ++i)
    sorted_.emplace_back(tags[i], static_cast<std::uint32_t>(i));
  std::sort(sorted_.begin(), sorted_.end());
  for (std::size_t i = 1; i < sorted_.size(); ++i)
    if (sorted_[i].first == sorted_[i - 1].first)
      cur.fail_at(err_pos,
                  "duplicate node tag " + std::to_string(sorted_[i].first));
}

std::uint32_t TagMap::find_sorted(std::int64_t tag) const {
  auto it = std::lower_bound(
      sorted_.begin(), sorted_.end(), tag,
      [](const auto& p, std::int64_t t) { return p.first < t; });
  if (it == sorted_.end() || it->first != tag) return kNone;
  return it->second;
}

}  // namespace tthex::text
