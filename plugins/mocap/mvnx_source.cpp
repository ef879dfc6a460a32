/// @file
/// Registers the "mvnx" mocap source: an Xsens MVN XML export (MVNX v3/v4).

#include <memory>

#include "mrqp/mocap/mvnx.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "playback_params.hpp"

MRQP_PLUGIN("mocap_mvnx") {
  using mrqp::ParamInfo;
  mrqp::TypeInfo info{
      "mvnx",
      "Xsens MVN XML export (MVNX v3/v4): the normal frames' segment poses",
      {ParamInfo{"file", "string", "", "MVNX file, relative to this YAML file", true}}};
  for (auto& p : mrqp::mocap_plugin::playbackParams()) info.params.push_back(p);
  registrar.addMocapSource(std::move(info), [](const mrqp::ConfigNode& c) {
    const auto file = c.resolvePath(c.get<std::string>("file"));
    mrqp::MvnxData data = mrqp::readMvnx(file);
    return mrqp::mocap_plugin::playback(std::move(data.motion), file.string(), c);
  });
}
