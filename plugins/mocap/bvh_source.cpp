/// @file
/// Registers the "bvh" mocap source: a BVH file read through a joint-to-segment mapping.

#include <memory>

#include "mrqp/mocap/bvh.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "playback_params.hpp"

MRQP_PLUGIN("mocap_bvh") {
  using mrqp::ParamInfo;
  mrqp::TypeInfo info{
      "bvh",
      "BVH motion file (any skeleton) mapped onto the 23 human segments",
      {
          ParamInfo{"file", "string", "", "BVH file, relative to this YAML file", true},
          ParamInfo{"mapping", "string", "",
                    "mapping YAML (joints to segments, up_axis, units); default: joints named "
                    "after the 23 Xsens segments, Z up, metres"},
      }};
  for (auto& p : mrqp::mocap_plugin::playbackParams()) info.params.push_back(p);
  registrar.addMocapSource(std::move(info), [](const mrqp::ConfigNode& c) {
    const auto file = c.resolvePath(c.get<std::string>("file"));
    const std::string mappingFile = c.get<std::string>("mapping", "");
    const mrqp::BvhMapping mapping = mappingFile.empty()
                                         ? mrqp::xsensBvhMapping()
                                         : mrqp::loadBvhMapping(c.resolvePath(mappingFile));
    const mrqp::BvhData data = mrqp::readBvh(file);
    return mrqp::mocap_plugin::playback(mrqp::toHumanMotion(data, mapping, file.stem().string()),
                                        file.string(), c);
  });
}
