#include "motion_file.hpp"

#include <algorithm>
#include <cctype>

#include "mrqp/error.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/mvnx.hpp"

namespace mrqp::app {

namespace fs = std::filesystem;

std::optional<HumanMotion> readMotionFile(const fs::path& file, const std::string& mapping) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".bvh") {
    // The demos keep their mapping beside the BVH files; use it when none is given.
    const fs::path beside = file.parent_path() / "xsens23.mapping.yaml";
    const BvhMapping m = !mapping.empty()     ? loadBvhMapping(mapping)
                         : fs::exists(beside) ? loadBvhMapping(beside)
                                              : xsensBvhMapping();
    return toHumanMotion(readBvh(file), m, file.stem().string());
  }
  if (!mapping.empty()) throw ConfigError("--mapping applies to BVH files only");
  if (ext == ".mvnx") return readMvnx(file).motion;
  return std::nullopt;
}

void addMappingOption(CLI::App& cmd, std::string& mapping) {
  cmd.add_option("--mapping", mapping,
                 "BVH joint-to-segment mapping YAML (default: xsens23.mapping.yaml beside the "
                 "BVH, else joints named after the 23 segments)")
      ->check(CLI::ExistingFile);
}

}  // namespace mrqp::app
