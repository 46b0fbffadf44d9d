// Numbers as text, one place for every message, export and file writer: the exact printf conversions the
// project has always written ("%.*g", "%.*f", "%+.*f"), without a fixed buffer that could cut a long number.
//
// Usage:
//   gesture::FormatNumber(0.15);         // "0.15"        (printf "%g")
//   gesture::FormatNumber(1234.5678, 4); // "1235"        (printf "%.4g")
//   gesture::FormatFixed(-12.345, 1);    // "-12.3"       (printf "%.1f")
//   gesture::FormatSignedFixed(80, 1);   // "+80.0"       (printf "%+.1f")
//
// All three round the exact binary value to nearest, ties to even (0.125 -> "0.12", 2.5 -> "2", and 1.005, which
// is 1.00499999999999989... in binary, -> "1.00"); keep the sign of negative zero and of negative values that
// round to zero ("-0", "-0.0"); and write infinities and NaN as printf does ("inf", "-inf", "nan", "-nan").
// The decimal point is '.': the program never changes the C locale.
#pragma once

#include <string>

namespace gesture {

// printf "%.*g": `significant_digits` significant digits (0 counts as 1), trailing zeros and a trailing '.'
// dropped; exponent form ("1.23457e+06", "1e-05") when the decimal exponent is below -4 or at least
// `significant_digits`. FormatNumber(100000) = "100000", FormatNumber(1e6) = "1e+06", FormatNumber(-0.0) = "-0".
std::string FormatNumber(double v, int significant_digits = 6);

// printf "%.*f" ("2.000", "-0.0"), bounded: from magnitude 1e15 on "%.6g" (1e20 -> "1e+20", 1e308 -> "1e+308"),
// never hundreds of integer digits. FormatFixed(2.0, 3) = "2.000", FormatFixed(-0.04, 1) = "-0.0".
std::string FormatFixed(double v, int decimals);

// printf "%+.*f": FormatFixed with a '+' before every value without a minus sign, zero included
// ("+0.0", "+inf", "+nan"); negative zero stays "-0.0". From magnitude 1e15 on: "%+.6g" ("+1e+300").
std::string FormatSignedFixed(double v, int decimals);

}  // namespace gesture
