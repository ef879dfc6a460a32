#include "mrqp/plugin/build_facts.hpp"

#include <fmt/format.h>

#include <vector>

namespace mrqp {

BuildFacts coreBuildFacts() {
  return MRQP_BUILD_FACTS;
}

std::string buildFactsMismatch(const BuildFacts& plugin, const BuildFacts& core) {
  struct Fact {
    const char* name;
    int BuildFacts::*field;
  };
  // In the order a reader fixes them: the definitions first, then what follows from them.
  static const Fact kFacts[] = {
      {"EIGEN_MAX_ALIGN_BYTES", &BuildFacts::eigenMaxAlignBytes},
      {"EIGEN_MAX_STATIC_ALIGN_BYTES", &BuildFacts::eigenMaxStaticAlignBytes},
      {"EIGEN_MALLOC_ALREADY_ALIGNED", &BuildFacts::eigenMallocAlreadyAligned},
      {"alignof(Eigen::Matrix4d)", &BuildFacts::alignofMatrix4d},
      {"sizeof(std::string)", &BuildFacts::sizeofString},
      {"sizeof(mrqp::ConfigNode)", &BuildFacts::sizeofConfigNode},
  };
  std::vector<std::string> theirs, ours;
  for (const Fact& f : kFacts) {
    if (plugin.*f.field == core.*f.field) continue;
    theirs.push_back(fmt::format("{}={}", f.name, plugin.*f.field));
    ours.push_back(std::to_string(core.*f.field));
  }
  if (theirs.empty()) return "";
  return fmt::format("{}, mrqp_core with {}", fmt::join(theirs, ", "), fmt::join(ours, ", "));
}

}  // namespace mrqp
