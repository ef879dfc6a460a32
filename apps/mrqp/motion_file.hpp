#pragma once
// Reading a demonstration file for the subcommands that take one (detect-events, mocap-play).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp::app {

/// The motion in a BVH (through `mapping`, else xsens23.mapping.yaml beside the file, else
/// joints named after the 23 segments) or MVNX file; nullopt for any other extension.
/// Throws ConfigError when `mapping` is given for a non-BVH file.
std::optional<HumanMotion> readMotionFile(const std::filesystem::path& file,
                                          const std::string& mapping);

/// Adds the `--mapping` option that readMotionFile() takes.
void addMappingOption(CLI::App& cmd, std::string& mapping);

}  // namespace mrqp::app
