// focusjet: a number as text (format.hpp).
#include "common/format.hpp"

#include <cstdio>

namespace fj {

std::string format_number(double x, int significant_digits) {
  const int n = std::snprintf(nullptr, 0, "%.*g", significant_digits, x);
  std::string s(static_cast<std::size_t>(n), '\0');
  std::snprintf(s.data(), s.size() + 1, "%.*g", significant_digits, x);
  return s;
}

}  // namespace fj
