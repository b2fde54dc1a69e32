// tthex -- whole-token number parsing for option values and specs ("box:...",
// "1,2,3"): the token must be one number, finite, in range; `what` names the
// option or field in the message.
#pragma once

#include <string_view>
#include <vector>

namespace tthex {

//! \throw InvalidInput "<what>: not a finite number: '<s>'" (or out of range)
double parse_real(std::string_view s, std::string_view what);
//! \throw InvalidInput "<what>: not a whole number: '<s>'" (or out of range)
long long parse_integer(std::string_view s, std::string_view what);
//! "1,2,3": n numbers (n = 0: any count >= 1). \throw InvalidInput
std::vector<double> parse_reals(std::string_view s, std::string_view what,
                                std::size_t n);

}  // namespace tthex
