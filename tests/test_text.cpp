// Number parsing and message escaping shared by the readers.
#include <gtest/gtest.h>

#include "base/text.h"

using namespace troupe::base;

TEST(ParseFiniteDouble, AcceptsDecimalForms) {
  double v = 0;
  EXPECT_TRUE(troupe::base::parse_finite_double("12.5", v));
  EXPECT_DOUBLE_EQ(v, 12.5);
  EXPECT_TRUE(troupe::base::parse_finite_double("+1e2", v));
  EXPECT_DOUBLE_EQ(v, 100);
  EXPECT_TRUE(troupe::base::parse_finite_double("-2.5E-1", v));
  EXPECT_DOUBLE_EQ(v, -0.25);
  EXPECT_TRUE(troupe::base::parse_finite_double("7.8000000e+02", v));
  EXPECT_DOUBLE_EQ(v, 780);
}

TEST(ParseFiniteDouble, RefusesEverythingElse) {
  double v = 0;
  for (const char* bad : {"", "+", "+-1", "abc", "1.5x", "0x14", "nan", "-inf", "1e999", "1e-400", "1,5", " 1"})
    EXPECT_FALSE(troupe::base::parse_finite_double(bad, v)) << bad;
}

TEST(EscapeControl, EscapesControlBytesKeepsUtf8) {
  EXPECT_EQ(troupe::base::escape_control("Hips"), "Hips");
  EXPECT_EQ(troupe::base::escape_control(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(troupe::base::escape_control("\x1b[31m"), "\\x1b[31m");
  EXPECT_EQ(troupe::base::escape_control("\x7f"), "\\x7f");
  EXPECT_EQ(troupe::base::escape_control("H\xc3\xbc"
                                         "fte"),
            "H\xc3\xbc"
            "fte");                                                            // "Hüfte"
  EXPECT_EQ(troupe::base::escape_control("\xe8\x85\xb0"), "\xe8\x85\xb0");     // a CJK character
  EXPECT_EQ(troupe::base::escape_control("\xff\xfe"), "\\xff\\xfe");           // not UTF-8
  EXPECT_EQ(troupe::base::escape_control("\xc3"), "\\xc3");                    // cut sequence
  EXPECT_EQ(troupe::base::escape_control("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a UTF-16 surrogate
}

TEST(QuoteToken, QuotesCutsAndNamesTheEnd) {
  EXPECT_EQ(troupe::base::quote_token("JOINT"), "'JOINT'");
  EXPECT_EQ(troupe::base::quote_token(""), "end of file");
  EXPECT_EQ(troupe::base::quote_token("abcdefghij", 4), "'abcd...'");
  EXPECT_EQ(troupe::base::quote_token(std::string("\x01x", 2)), "'\\x01x'");
}
