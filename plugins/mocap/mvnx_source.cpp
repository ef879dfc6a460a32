/// @file
/// Registers the "mvnx" mocap source: an Xsens MVN XML export (MVNX v3/v4).

#include <memory>

#include "mrqp/config/schema.hpp"
#include "mrqp/mocap/mvnx.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "playback_params.hpp"

namespace {

struct MvnxSourceConfig {
  std::string file;
  double start = 0;
  std::optional<double> end;
  double speed = 1;
};

const mrqp::Binding<MvnxSourceConfig>& binding() {
  using C = MvnxSourceConfig;
  static const mrqp::Binding<C> b = [] {
    mrqp::Binding<C> s("mvnx",
                       "Xsens MVN XML export (MVNX v3/v4): the normal frames' segment poses");
    s.field("file", &C::file,
            {.doc = "MVNX file, relative to this YAML file", .required = true, .format = "path"});
    return mrqp::mocap_plugin::playbackFields(s);
  }();
  return b;
}

}  // namespace

MRQP_PLUGIN("mocap_mvnx") {
  registrar.addMocapSource(
      {"mvnx", binding().schema()->doc(), binding().schema()}, [](const mrqp::ConfigNode& c) {
        const MvnxSourceConfig o = binding().load(c);
        const auto file = c.resolvePath(o.file);
        mrqp::MvnxData data = mrqp::readMvnx(file);
        return mrqp::mocap_plugin::playback(std::move(data.motion), file.string(), c,
                                            {o.start, o.end, o.speed});
      });
}
