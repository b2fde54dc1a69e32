#include "core/text_scan.h"
#include "core/parse.h"

#include <gtest/gtest.h>

#include <string>

using namespace tthex;
using text::Scan;

// The one number rule, as every reader and the command line apply it.
TEST(TextScan, NumbersAreWholeTokensAndFinite) {
  std::int64_t i = 0;
  double d = 0;
  EXPECT_EQ(text::scan_int("42", i), Scan::kOk);
  EXPECT_EQ(i, 42);
  EXPECT_EQ(text::scan_int("-7", i), Scan::kOk);
  EXPECT_EQ(i, -7);
  for (const char* bad : {"", "4x", "4 ", "+4", "0x10", "1.5", "--1"})
    EXPECT_EQ(text::scan_int(bad, i), Scan::kMalformed) << bad;
  EXPECT_EQ(text::scan_int("+4", i, {.plus = true}), Scan::kOk);
  EXPECT_EQ(i, 4);
  EXPECT_EQ(text::scan_int("99999999999999999999", i), Scan::kOutOfRange);

  EXPECT_EQ(text::scan_real("1.5e3", d), Scan::kOk);
  EXPECT_EQ(d, 1500);
  for (const char* bad : {"", "1e", "1,5", "1.5x", "e3", "1D3", "+1"})
    EXPECT_EQ(text::scan_real(bad, d), Scan::kMalformed) << bad;
  for (const char* nf : {"nan", "inf", "-inf", "NaN"})
    EXPECT_EQ(text::scan_real(nf, d), Scan::kNotFinite) << nf;
  EXPECT_EQ(text::scan_real("1e999", d), Scan::kOutOfRange);
  EXPECT_EQ(text::scan_real("1.25D2", d, {.fortran_d = true}), Scan::kOk);
  EXPECT_EQ(d, 125);
  EXPECT_EQ(text::scan_real("+2d-1", d, {.plus = true, .fortran_d = true}),
            Scan::kOk);
  EXPECT_EQ(d, 0.2);
}

// The three ways numbers are read agree on the rule, each with its message.
TEST(TextScan, EveryCursorAppliesTheRule) {
  const std::string file = "f.txt";
  EXPECT_EQ(text::to_int("1.0e+01", "id", file, 3),
            10);  // integral reals in tet files
  EXPECT_THROW(text::to_int("1.5", "id", file, 3), InvalidInput);
  EXPECT_EQ(text::to_real("+1D1", "x", file, 3), 10.0);
  try {
    text::to_real("nan", "x", file, 3);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "f.txt: line 3: x 'nan' is not finite");
  }
  text::TextCursor c("  12 +3.5\n7x 8", file);
  EXPECT_EQ(c.integer("a"), 12);
  EXPECT_EQ(c.real("b"), 3.5);
  try {
    c.integer("c");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), "f.txt: line 2: expected c, found '7x'");
  }
  EXPECT_THROW(parse_real("inf", "--size"), InvalidInput);
  EXPECT_THROW(parse_integer("+3", "--n"), InvalidInput);
  EXPECT_EQ(parse_integer("3", "--n"), 3);
}
