// `mrqp mapping --propose FILE.bvh`: writes the joint-to-segment mapping of a BVH whose rig
// mrqp recognises by its joint names, with the up axis, units, heading, calibration frame and
// floor read from the file (docs/mocap.md, "The mapping file").

#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/mocap/bvh.hpp"

namespace mrqp::app {
namespace {

struct MappingOptions {
  std::string file;
  bool propose = false;
  int frame = 0;
  std::string out;
};

int run(const MappingOptions& o) {
  if (!o.propose)
    throw ConfigError("mrqp mapping: nothing to do: give --propose (mrqp mapping --help)");
  const BvhMappingProposal p = proposeBvhMapping(readBvh(o.file), o.frame);
  std::cerr << fmt::format("mapping: {} rig, {} segments found; up {}, units {}\n", p.rig, p.found,
                           p.upAxis, p.units);
  if (p.pose.empty())
    std::cerr << fmt::format(
        "mapping: warning: frame {} is no calibration pose ({}): the mapping has no "
        "orientation offsets; propose from a frame (--frame) or a file of this rig where the "
        "actor stands straight in an N-pose or a T-pose\n",
        o.frame, p.why);
  else
    std::cerr << fmt::format("mapping: orientation offsets from frame {}, an {}\n", o.frame,
                             p.pose == "t-pose" ? "T-pose" : "N-pose");
  if (o.out.empty()) {
    std::cout << p.yaml;
    return kExitSuccess;
  }
  std::ofstream f(o.out);
  if (!(f << p.yaml)) throw Error(fmt::format("{}: cannot be written", o.out));
  std::cerr << "mapping: written to " << o.out << "\n";
  return kExitSuccess;
}

void addMappingCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<MappingOptions>();
  CLI::App* cmd = app.add_subcommand(
      "mapping",
      "Propose the joint-to-segment mapping of a BVH file from its rig's joint names (CC_Base_*, "
      "mixamorig:*, CMU, Xsens), with its up axis, units and calibration frame");
  cmd->add_option("file", o->file, "BVH file")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--propose", o->propose, "Write a proposed mapping (YAML)");
  cmd->add_option("--frame", o->frame,
                  "Frame read for the up axis, units and calibration pose (an N-pose or "
                  "T-pose; frame 0 of CMU's conversions)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--out", o->out, "Write the mapping to this file instead of printing it");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(57, addMappingCommand);

}  // namespace mrqp::app
