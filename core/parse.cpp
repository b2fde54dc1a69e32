#include "core/parse.h"

#include "core/error.h"

#include <charconv>
#include <cmath>
#include <string>

namespace tthex {

double parse_real(std::string_view s, std::string_view what) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range)
    throw InvalidInput(std::string(what) + ": number out of range: '" +
                       std::string(s) + "'");
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() ||
      !std::isfinite(v))
    throw InvalidInput(std::string(what) + ": not a finite number: '" +
                       std::string(s) + "'");
  return v;
}

long long parse_integer(std::string_view s, std::string_view what) {
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec == std::errc::result_out_of_range)
    throw InvalidInput(std::string(what) + ": integer out of range: '" +
                       std::string(s) + "'");
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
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
