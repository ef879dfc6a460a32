#pragma once
/// @file
/// Shared by the benchmarks: the smoke mode in which ctest runs them (BenchSmoke.*), a few
/// iterations each, to catch a benchmark that crashes or throws, not to time anything.

#include <algorithm>
#include <cstdint>
#include <cstdlib>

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

/// A benchmark's minimum time (s): `seconds`, or 1 ms in smoke mode.
inline double minTime(double seconds) {
  return smoke() ? 1e-3 : seconds;
}

}  // namespace mrqp::bench
