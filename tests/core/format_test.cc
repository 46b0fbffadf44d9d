#include "core/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gesture {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::nan("");

TEST(FormatTest, NumberIsPrintfG) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.333333");
  EXPECT_EQ(FormatNumber(2.50), "2.5");
  EXPECT_EQ(FormatNumber(100000.0), "100000");
  EXPECT_EQ(FormatNumber(1e6), "1e+06");
  EXPECT_EQ(FormatNumber(1234567.0), "1.23457e+06");
  EXPECT_EQ(FormatNumber(0.0001), "0.0001");
  EXPECT_EQ(FormatNumber(0.00001), "1e-05");
  EXPECT_EQ(FormatNumber(-42.5), "-42.5");
  EXPECT_EQ(FormatNumber(1e300), "1e+300");
  EXPECT_EQ(FormatNumber(-1e-300), "-1e-300");
}

TEST(FormatTest, NumberSignificantDigits) {
  EXPECT_EQ(FormatNumber(1234.5678, 4), "1235");
  EXPECT_EQ(FormatNumber(0.123456, 4), "0.1235");
  EXPECT_EQ(FormatNumber(12345.0, 4), "1.234e+04");  // exactly halfway: ties to even
  EXPECT_EQ(FormatNumber(0.15, 3), "0.15");
  EXPECT_EQ(FormatNumber(1.005, 3), "1");
  EXPECT_EQ(FormatNumber(0.1 + 0.2, 10), "0.3");
  EXPECT_EQ(FormatNumber(0.1 + 0.2, 17), "0.30000000000000004");
  EXPECT_EQ(FormatNumber(123456789.0, 10), "123456789");
  EXPECT_EQ(FormatNumber(1e10, 10), "1e+10");
  EXPECT_EQ(FormatNumber(1234.5678, 10), "1234.5678");
  EXPECT_EQ(FormatNumber(7.7, 1), "8");
  EXPECT_EQ(FormatNumber(7.7, 0), "8");  // 0 counts as 1
}

TEST(FormatTest, FixedIsPrintfF) {
  EXPECT_EQ(FormatFixed(2.0, 3), "2.000");
  EXPECT_EQ(FormatFixed(-12.345, 1), "-12.3");
  EXPECT_EQ(FormatFixed(0.5, 0), "0");  // ties to even
  EXPECT_EQ(FormatFixed(2.5, 0), "2");
  EXPECT_EQ(FormatFixed(3.5, 0), "4");
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");
  EXPECT_EQ(FormatFixed(0.375, 2), "0.38");
  EXPECT_EQ(FormatFixed(1.005, 2), "1.00");  // 1.00499999999999989... in binary
  EXPECT_EQ(FormatFixed(1e14, 0), "100000000000000");
  EXPECT_EQ(FormatFixed(123456.7891234, 6), "123456.789123");
  EXPECT_EQ(FormatFixed(1.0 / 3.0, 20), "0.33333333333333331483");
}

// A hostile input's 1e308 must not become a 309-digit number in a message or file: from magnitude 1e15 on the
// fixed formats write "%.6g"; below it they stay printf "%f" digit for digit.
TEST(FormatTest, FixedIsBoundedForHugeValues) {
  EXPECT_EQ(FormatFixed(1e300, 1), "1e+300");
  EXPECT_EQ(FormatFixed(-1e300, 0), "-1e+300");
  EXPECT_EQ(FormatSignedFixed(1e300, 2), "+1e+300");
  EXPECT_EQ(FormatSignedFixed(-1e308, 1), "-1e+308");
  EXPECT_EQ(FormatFixed(1e308, 1), "1e+308");
  EXPECT_EQ(FormatFixed(1234567890123456789.0, 3), "1.23457e+18");
  EXPECT_EQ(FormatFixed(1e15, 0), "1e+15");
  EXPECT_EQ(FormatFixed(999999999999999.0, 0), "999999999999999");  // just below: every digit
  EXPECT_EQ(FormatFixed(123456789012.345, 1), "123456789012.3");
  for (const double v : {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 1e200, 5e15}) {
    EXPECT_LE(FormatFixed(v, 20).size(), 16u) << v;
    EXPECT_LE(FormatSignedFixed(v, 20).size(), 16u) << v;
  }
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::infinity(), 1), "inf");
}

TEST(FormatTest, NegativeZeroKeepsItsSign) {
  EXPECT_EQ(FormatNumber(-0.0), "-0");
  EXPECT_EQ(FormatNumber(-0.0, 10), "-0");
  EXPECT_EQ(FormatFixed(-0.0, 3), "-0.000");
  EXPECT_EQ(FormatFixed(-0.04, 1), "-0.0");  // rounds to zero, keeps the minus
  EXPECT_EQ(FormatFixed(0.0, 1), "0.0");
  EXPECT_EQ(FormatSignedFixed(-0.0, 1), "-0.0");
  EXPECT_EQ(FormatSignedFixed(-0.04, 1), "-0.0");
  EXPECT_EQ(FormatSignedFixed(0.0, 1), "+0.0");
}

TEST(FormatTest, SignedFixedAlwaysHasASign) {
  EXPECT_EQ(FormatSignedFixed(12.34, 1), "+12.3");
  EXPECT_EQ(FormatSignedFixed(-12.36, 1), "-12.4");
  EXPECT_EQ(FormatSignedFixed(80.0, 0), "+80");
  EXPECT_EQ(FormatSignedFixed(-160.0, 1), "-160.0");
}

TEST(FormatTest, InfinityAndNanAsPrintf) {
  EXPECT_EQ(FormatNumber(kInf), "inf");
  EXPECT_EQ(FormatNumber(-kInf, 10), "-inf");
  EXPECT_EQ(FormatNumber(kNan), "nan");
  EXPECT_EQ(FormatNumber(-kNan), "-nan");
  EXPECT_EQ(FormatFixed(kInf, 2), "inf");
  EXPECT_EQ(FormatFixed(-kInf, 2), "-inf");
  EXPECT_EQ(FormatFixed(kNan, 1), "nan");
  EXPECT_EQ(FormatSignedFixed(kInf, 1), "+inf");
  EXPECT_EQ(FormatSignedFixed(-kInf, 1), "-inf");
  EXPECT_EQ(FormatSignedFixed(kNan, 1), "+nan");
}

}  // namespace
}  // namespace gesture
