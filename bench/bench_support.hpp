#pragma once
/// @file
/// Shared by the benchmarks: the smoke mode in which ctest runs them (BenchSmoke.*), a few
/// iterations each, to catch a benchmark that crashes or throws, not to time anything.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace mrqp::bench {

/// True when the environment variable MRQP_BENCH_SMOKE is set (and not "0").
inline bool smoke() {
  const char* v = std::getenv("MRQP_BENCH_SMOKE");
  return v != nullptr && *v != '\0' && *v != '0';
}

/// A benchmark's fixed iteration count: `n`, or at most 3 in smoke mode.
inline std::int64_t iterations(std::int64_t n) {
  return smoke() ? std::min<std::int64_t>(n, 3) : n;
}

/// The `p` quantile (0..1) of `v`, the sample nearest its rank; 0 for no sample. Reorders v.
inline double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// A benchmark's minimum time (s): `seconds`, or 1 ms in smoke mode.
inline double minTime(double seconds) {
  return smoke() ? 1e-3 : seconds;
}

}  // namespace mrqp::bench
