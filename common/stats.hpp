// focusjet: the sample statistics of repeated runs (sweep repeats, the comparison study's seeds).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace fj {

/// Mean, sample standard deviation (n - 1 in the denominator; 0 for one value) and standard
/// error of the mean (std / sqrt(n)) of a set of values; n = 0 gives NaN for all three.
struct SampleStats {
  std::size_t n = 0;
  double mean = NAN;
  double std = NAN;
  double std_error = NAN;
};

/// The statistics of `x` (two passes: no cancellation for nearly equal values).
inline SampleStats sample_stats(const std::vector<double>& x) {
  SampleStats s;
  s.n = x.size();
  if (x.empty()) return s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / static_cast<double>(s.n - 1)) : 0.0;
  s.std_error = s.std / std::sqrt(static_cast<double>(s.n));
  return s;
}

}  // namespace fj
