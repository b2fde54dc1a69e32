#include "core/parse.h"

#include "core/error.h"
#include "core/text_scan.h"

#include <string>

namespace tthex {

double parse_real(std::string_view s, std::string_view what) {
  double v = 0;
  const text::Scan r = text::scan_real(s, v);
  if (r == text::Scan::kOutOfRange)
    throw InvalidInput(std::string(what) + ": number out of range: '" +
                       std::string(s) + "'");
  if (r != text::Scan::kOk)
    throw InvalidInput(std::string(what) + ": not a finite number: '" +
                       std::string(s) + "'");
  return v;
}

long long parse_integer(std::string_view s, std::string_view what) {
  std::int64_t v = 0;
  const text::Scan r = text::scan_int(s, v);
  if (r == text::Scan::kOutOfRange)
    throw InvalidInput(std::string(what) + ": integer out of range: '" +
                       std::string(s) + "'");
  if (r != text::Scan::kOk)
    throw InvalidInput(std::string(what) + ": not a whole number: '" +
                       std::string(s) + "'");
  return v;
}

std::vector<double> parse_reals(std::string_view s, std::string_view what,
                                std::size_t n) {
  std::vector<double> v;
  std::size_t at = 0;
  for (;;) {  // comma-separated fields, empty ones included
    const std::size_t comma = s.find(',', at);
    v.push_back(parse_real(s.substr(at, comma - at), what));
    if (comma == std::string_view::npos) break;
    at = comma + 1;
  }
  if (n > 0 && v.size() != n)
    throw InvalidInput(std::string(what) + ": needs " + std::to_string(n) +
                       " comma-separated numbers, got " +
                       std::to_string(v.size()) + " in '" + std::string(s) +
                       "'");
  return v;
}

}  // namespace tthex
