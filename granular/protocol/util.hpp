// focusjet granular/protocol: small helpers shared by the protocol's run kinds (jet, repose).
#pragma once

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "common/format.hpp"
#include "granular/system.hpp"

namespace fj::granular::protocol {

/// Mass-weighted rms speed of the grains still in the domain [m/s].
inline double rms_speed(const System& s) {
  double m = 0, e = 0;
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    if (s.p.lost[i]) continue;
    m += s.p.m_kg[i];
    e += s.p.m_kg[i] * norm2(s.p.v_m_per_s[i]);
  }
  return m > 0 ? std::sqrt(e / m) : 0.0;
}

}  // namespace fj::granular::protocol
