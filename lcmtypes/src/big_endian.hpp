#pragma once
// LCM writes every integer big-endian (network order), in logs and in messages alike.

#include <cstdint>

namespace mrqp::detail {

/// The signed big-endian integer of `bytes` (1, 2, 4 or 8) bytes at `p`, sign-extended.
inline std::int64_t readBigEndian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v = (v << 8) | p[k];
  if (bytes < 8 && (v >> (8 * bytes - 1)) & 1) v |= ~std::uint64_t{0} << (8 * bytes);
  return static_cast<std::int64_t>(v);
}

}  // namespace mrqp::detail
