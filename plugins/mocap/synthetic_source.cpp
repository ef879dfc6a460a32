/// @file
/// Registers the "synthetic" mocap source: a built-in procedural demonstration generated
/// frame by frame from the kinematic human (tests and CI without files). The generators are
/// mrqp_demo_gen's (apps/mrqp-demo-gen), linked into this module.

#include <fmt/format.h>

#include <cmath>
#include <memory>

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

}  // namespace

MRQP_PLUGIN("mocap_synthetic") {
  using mrqp::ParamInfo;
  mrqp::TypeInfo info{
      "synthetic",
      "Procedural human motion generated on the fly (no file)",
      {
          ParamInfo{"demo", "string", "stand",
                    "stand, wave, squat, box_lift, door_open or bag_retrieval"},
          ParamInfo{"duration", "number", "", "length of the stream (s); default: the demo's own"},
          ParamInfo{"rate", "number", "60", "frames per second"},
      }};
  registrar.addMocapSource(
      std::move(info), [](const mrqp::ConfigNode& c) -> std::unique_ptr<mrqp::MocapSource> {
        const std::string demo = c.get<std::string>("demo", "stand");
        std::unique_ptr<mrqp::demo_gen::DemoScript> script;
        try {
          script = mrqp::demo_gen::makeDemoScript(demo);
        } catch (const mrqp::Error& e) {
          c["demo"].fail(e.what());
        }
        const double duration = c.getPositive("duration", script->duration());
        const double rate = c.getPositive("rate", 60.0);
        return std::make_unique<SyntheticSource>(std::move(script), duration, rate);
      });
}
