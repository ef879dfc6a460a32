/// @file
/// Registers the "synthetic" mocap source: a built-in procedural demonstration generated
/// frame by frame from the kinematic human (tests and CI without files). The generators are
/// mrqp_demo_gen's (apps/mrqp-demo-gen), linked into this module.

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "mrqp/config/schema.hpp"
#include "mrqp/demo_gen/demonstrations.hpp"
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace {

// Frames are computed when asked for, at i / rate for i = 0 .. duration * rate.
class SyntheticSource final : public mrqp::MocapSource {
 public:
  SyntheticSource(std::unique_ptr<mrqp::demo_gen::DemoScript> script, double duration, double rate)
      : script_(std::move(script)),
        rate_(rate),
        count_(static_cast<long>(std::floor(duration * rate + 1e-9)) + 1) {
    info_.name = script_->name();
    info_.frameRate = rate;
    info_.origin = fmt::format("synthetic:{}", script_->name());
  }
  const mrqp::MocapInfo& info() const override { return info_; }
  bool isLive() const override { return false; }
  std::optional<mrqp::HumanFrame> next(double /*timeoutSeconds*/) override {
    if (next_ >= count_) return std::nullopt;
    mrqp::HumanFrame f;
    f.index = next_;
    f.time = static_cast<double>(next_) / rate_;
    script_->frameAt(f.time, f);
    mrqp::checkFrameFinite(f, info_.origin);
    ++next_;
    return f;
  }

 private:
  std::unique_ptr<mrqp::demo_gen::DemoScript> script_;
  mrqp::MocapInfo info_;
  double rate_;
  long count_;
  long next_ = 0;
};

struct SyntheticConfig {
  std::string demo = "stand";
  std::optional<double> duration;
  double rate = 60;
};

const mrqp::Binding<SyntheticConfig>& binding() {
  using C = SyntheticConfig;
  static const mrqp::Binding<C> b = std::move(
      mrqp::Binding<C>("synthetic", "Procedural human motion generated on the fly (no file)")
          .field("demo", &C::demo,
                 {.doc = "stand, wave, squat, box_lift, door_open or bag_retrieval"})
          .field("duration", &C::duration,
                 {.doc = "length of the stream",
                  .unit = "s",
                  .min = 0.0,
                  .exclusiveMin = true,
                  .defaultText = "the demo's own"})
          .field("rate", &C::rate,
                 {.doc = "frames per second", .unit = "Hz", .min = 0.0, .exclusiveMin = true}));
  return b;
}

}  // namespace

MRQP_PLUGIN("mocap_synthetic") {
  registrar.addMocapSource({"synthetic", binding().schema()->doc(), binding().schema()},
                           [](const mrqp::ConfigNode& c) -> std::unique_ptr<mrqp::MocapSource> {
                             const SyntheticConfig o = binding().load(c);
                             std::unique_ptr<mrqp::demo_gen::DemoScript> script;
                             try {
                               script = mrqp::demo_gen::makeDemoScript(o.demo);
                             } catch (const mrqp::Error& e) {
                               c["demo"].fail(e.what());
                             }
                             return std::make_unique<SyntheticSource>(
                                 std::move(script), o.duration.value_or(script->duration()),
                                 o.rate);
                           });
}
