#pragma once
/// @file
/// Counting the heap allocations of a test binary, for the tests that check that a tick, a
/// warm solve or a telemetry capture allocates nothing.
///
/// Linking this in replaces the binary's allocators: every operator new (plain, array,
/// nothrow, aligned) and, with glibc, malloc, calloc and realloc themselves, which Eigen and
/// SuiteSparse allocate with (glibc forwards to its __libc_* entry points for exactly this).
/// Each allocation is counted once, whichever way it was made. In the sanitizer build
/// (MRQP_SANITIZE) nothing is replaced: AddressSanitizer's allocation hook counts instead.

namespace mrqp::testing {

/// Counts allocations made while it is alive and not paused. Counters do not nest.
class AllocationCounter {
 public:
  /// Starts counting from zero.
  AllocationCounter();
  /// Stops counting.
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  /// Allocations counted so far.
  long count() const;
  /// Stops counting until resume(): the allocations of a setup step between measured ones.
  void pause();
  void resume();
};

}  // namespace mrqp::testing
