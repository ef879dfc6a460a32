/// @file
/// Registers the "bvh" mocap source: a BVH file read through a joint-to-segment mapping.

#include <memory>

#include "mrqp/config/schema.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/plugin/plugin.hpp"
#include "playback_params.hpp"

namespace {

struct BvhSourceConfig {
  std::string file, mapping;
  double start = 0;
  std::optional<double> end;
  double speed = 1;
};

const mrqp::Binding<BvhSourceConfig>& binding() {
  using C = BvhSourceConfig;
  static const mrqp::Binding<C> b = [] {
    mrqp::Binding<C> s("bvh", "BVH motion file (any skeleton) mapped onto the 23 human segments");
    s.field("file", &C::file,
            {.doc = "BVH file, relative to this YAML file", .required = true, .format = "path"})
        .field("mapping", &C::mapping,
               {.doc = "mapping YAML (joints to segments, up_axis, units)",
                .format = "path",
                .defaultText = "joints named after the 23 Xsens segments, Z up, metres"});
    return mrqp::mocap_plugin::playbackFields(s);
  }();
  return b;
}

}  // namespace

MRQP_PLUGIN("mocap_bvh") {
  registrar.addMocapSource(
      {"bvh", binding().schema()->doc(), binding().schema()}, [](const mrqp::ConfigNode& c) {
        const BvhSourceConfig o = binding().load(c);
        const auto file = c.resolvePath(o.file);
        const mrqp::BvhMapping mapping = o.mapping.empty()
                                             ? mrqp::xsensBvhMapping()
                                             : mrqp::loadBvhMapping(c.resolvePath(o.mapping));
        const mrqp::BvhData data = mrqp::readBvh(file);
        return mrqp::mocap_plugin::playback(
            mrqp::toHumanMotion(data, mapping, file.stem().string()), file.string(), c,
            {o.start, o.end, o.speed});
      });
}
