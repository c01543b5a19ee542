// focusjet: a number as text, the one formatter of log lines, messages, run names and the
// numbers written into cases and tables.
#pragma once

#include <string>

namespace fj {

/// x with `significant_digits` significant digits in the shortest of fixed and scientific
/// notation, as printf's "%.<n>g" and std::ostream's default notation with setprecision(n):
/// format_number(0.0012345) = "0.001234", format_number(1.5e7) = "1.5e+07", "inf", "-inf", "nan".
std::string format_number(double x, int significant_digits = 4);

}  // namespace fj
