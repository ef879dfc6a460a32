// Built with a narrower Eigen alignment than mrqp::core pins, as a consumer overriding
// mrqp's compile definitions would be: the loader must refuse it before it runs.
#undef EIGEN_MAX_ALIGN_BYTES
#undef EIGEN_MAX_STATIC_ALIGN_BYTES
#define EIGEN_MAX_ALIGN_BYTES 16
#define EIGEN_MAX_STATIC_ALIGN_BYTES 16
// Eigen's own aligned allocator, as the core has with its pinned 32 on any -march: only the
// alignments differ, so the expected message is the same on every build machine.
#define EIGEN_MALLOC_ALREADY_ALIGNED 0
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("test_layout") {}
