// fj::format_number (common/format.hpp): the one number formatter gives the text of
// std::ostream's default notation with setprecision(n), which the files and messages it replaced
// were written with, for every precision the code uses and values across the double range.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "common/format.hpp"

namespace {

std::string ostream_text(double x, int n) {
  std::ostringstream os;
  os << std::setprecision(n) << x;
  return os.str();
}

TEST(FormatNumber, EqualsTheStreamNotationAtEveryPrecisionUsed) {
  const double inf = std::numeric_limits<double>::infinity();
  const double values[] = {0.0,         -0.0,          1.0,
                           -2.5,        0.1,           1.0 / 3.0,
                           1e-300,      4.9e-324,      1.7976931348623157e308,
                           123456789.0, 0.00012345678, 9.99995,
                           99999.5,     1e5,           1e-5,
                           -7.25e-12,   inf,           -inf,
                           std::nan("")};
  for (int n : {1, 3, 4, 5, 6, 9, 10, 12, 15, 17})
    for (double x : values) EXPECT_EQ(fj::format_number(x, n), ostream_text(x, n)) << x << " " << n;
}

TEST(FormatNumber, SignificantDigits) {
  EXPECT_EQ(fj::format_number(0.0012345), "0.001234");  // default: 4 digits
  EXPECT_EQ(fj::format_number(1.5e7), "1.5e+07");
  EXPECT_EQ(fj::format_number(2.0 / 3.0, 6), "0.666667");
  EXPECT_EQ(fj::format_number(1e300, 40).size(), 46u);  // (longer than any fixed buffer of 32)
}

}  // namespace
