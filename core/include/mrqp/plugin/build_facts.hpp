#pragma once
/// @file
/// The build facts a plugin and libmrqp_core must share to pass Eigen objects, strings and
/// configuration nodes to each other: recorded by MRQP_PLUGIN in the plugin's entry and
/// compared by the loader, which refuses a mismatching plugin instead of letting it crash
/// (a different Eigen alignment typically shows as std::bad_alloc or a bad free).

#include <Eigen/Core>
#include <string>

#include "mrqp/config/config.hpp"

namespace mrqp {

/// Layout-relevant facts of one build, each the value the compiler saw in that build.
/// mrqp::core pins the Eigen ones with PUBLIC compile definitions (EIGEN_MAX_ALIGN_BYTES=32,
/// EIGEN_MAX_STATIC_ALIGN_BYTES=32), so any -march agrees with them.
struct BuildFacts {
  /// EIGEN_MAX_ALIGN_BYTES: the alignment Eigen assumes of dynamic-size storage.
  int eigenMaxAlignBytes;
  /// EIGEN_MAX_STATIC_ALIGN_BYTES: the alignas of fixed-size types (Vector4d, Matrix4d).
  int eigenMaxStaticAlignBytes;
  /// 1 when Eigen's heap blocks come from plain malloc, 0 when from its own aligned
  /// allocator (which keeps the malloc'd pointer before each block): a block one kind
  /// allocates, the other cannot free. Follows EIGEN_DEFAULT_ALIGN_BYTES, which is at least
  /// what the -march implies, whatever EIGEN_MAX_ALIGN_BYTES says.
  int eigenMallocAlreadyAligned;
  /// alignof(Eigen::Matrix4d), the result of the above in a type every side uses.
  int alignofMatrix4d;
  /// sizeof(std::string): 32 with libstdc++'s C++11 ABI, 8 with the old one.
  int sizeofString;
  /// sizeof(mrqp::ConfigNode): what every factory receives (yaml-cpp's node inside).
  int sizeofConfigNode;
};

/// libmrqp_core's own facts (MRQP_BUILD_FACTS compiled into the core).
BuildFacts coreBuildFacts();

/// What differs between a plugin's facts and the core's, as "EIGEN_MAX_ALIGN_BYTES=16,
/// EIGEN_MAX_STATIC_ALIGN_BYTES=16, mrqp_core with 32, 32"; empty when they agree.
std::string buildFactsMismatch(const BuildFacts& plugin, const BuildFacts& core);

}  // namespace mrqp

/// The BuildFacts of the translation unit that expands it. A macro, not an inline function:
/// an inline function is one symbol that the dynamic linker would bind, in the plugin, to
/// the core's copy, and it would report the core's facts instead of the plugin's.
#define MRQP_BUILD_FACTS                                                                   \
  ::mrqp::BuildFacts {                                                                     \
    EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES,                                   \
        (EIGEN_DEFAULT_ALIGN_BYTES == 0 || EIGEN_MALLOC_ALREADY_ALIGNED) ? 1 : 0,          \
        static_cast<int>(alignof(Eigen::Matrix4d)), static_cast<int>(sizeof(std::string)), \
        static_cast<int>(sizeof(::mrqp::ConfigNode))                                       \
  }
