#include "mrqp/lcm/lcm_mocap_source.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <lcm/lcm-cpp.hpp>

#include "mrqp/error.hpp"

namespace mrqp {

// LCM 1.3.1 has no lambda subscriptions: a plain function forwards to the source.
struct LcmMocapSourceHandler {
  static void handle(const lcm::ReceiveBuffer* rbuf, const std::string&, LcmMocapSource* source) {
    source->onMessage(rbuf->data, static_cast<int>(rbuf->data_size));
  }
};

double LcmMocapSource::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

LcmMocapSource::LcmMocapSource(LcmMocapOptions options)
    : options_(std::move(options)), buffer_(options_.buffer) {
  if (options_.channel.empty()) throw Error("mocap source 'lcm': the channel name is empty");
  info_.name = options_.name.empty() ? "lcm:" + options_.channel : options_.name;
  info_.frameRate = options_.frameRate;
  info_.origin = fmt::format("{} channel {}", effectiveLcmUrl(options_.url), options_.channel);
  lcm_ = openLcm(options_.url, "mocap source 'lcm'");
  // The channel is a regular expression for LCM: match it literally.
  std::string pattern;
  for (char c : options_.channel) {
    if (std::string_view(".[]{}()\\*+?^$|").find(c) != std::string_view::npos) pattern += '\\';
    pattern += c;
  }
  lcm::Subscription* sub = lcm_->subscribeFunction(pattern, &LcmMocapSourceHandler::handle, this);
  // A player may send faster than real time: let LCM queue a burst rather than drop it.
  sub->setQueueCapacity(100000);
  thread_ = std::thread([this] { loop(); });
}

LcmMocapSource::~LcmMocapSource() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LcmMocapSource::loop() {
  while (!stop_) lcm_->handleTimeout(20);
}

void LcmMocapSource::onMessage(const void* data, int size) {
  // Decoding happens outside the lock only into scratch owned by this thread.
  const MocapDecode result = decodeMocap(data, size, scratchMsg_, scratchFrame_);
  {
    std::lock_guard lock(mutex_);
    const double t = now();
    switch (result) {
      case MocapDecode::Frame:
        buffer_.push(scratchFrame_, t);
        break;
      case MocapDecode::End:
        buffer_.end(scratchFrame_.index, t);
        break;
      default:
        buffer_.malformed();
        ++malformed_[toString(result)];
        break;
    }
  }
  arrived_.notify_all();
}

std::optional<HumanFrame> LcmMocapSource::next(double timeoutSeconds) {
  const double deadline = now() + std::max(0.0, timeoutSeconds);
  std::unique_lock lock(mutex_);
  for (;;) {
    const double t = now();
    if (auto f = buffer_.pop(t)) return f;
    if (buffer_.finished() || t >= deadline) return std::nullopt;
    // Wake for a new message, or when frames waiting behind a gap are due.
    double until = deadline;
    if (auto r = buffer_.releaseTime()) until = std::min(until, *r);
    arrived_.wait_for(lock, std::chrono::duration<double>(std::max(until - t, 1e-4)));
  }
}

MocapStreamStats LcmMocapSource::stats() const {
  std::lock_guard lock(mutex_);
  return buffer_.stats();
}

bool LcmMocapSource::finished() const {
  std::lock_guard lock(mutex_);
  return buffer_.finished();
}

std::map<std::string, long> LcmMocapSource::malformedByReason() const {
  std::lock_guard lock(mutex_);
  return malformed_;
}

long LcmMocapSource::overflowed() const {
  std::lock_guard lock(mutex_);
  return buffer_.overflowed();
}

namespace {

struct LcmSourceConfig {
  std::string url;
  std::string channel = kDefaultMocapChannel;
  std::string name;
  double frameRate = 0;
  int window = 8;
  double gapTimeout = 0.1;
  int buffer = 20000;
  int maxJump = 1000;
  double maxTimeJump = 10;
};

const Binding<LcmSourceConfig>& lcmSourceBinding() {
  using C = LcmSourceConfig;
  static const Binding<C> b = std::move(
      Binding<C>("lcm",
                 "Live mocap frames over LCM (mrqp mocap-play, or a live system), in frame order")
          .field("url", &C::url,
                 {.doc = "LCM URL (add &recv_buf_size=4194304 for fast players)",
                  .defaultText = "LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0"})
          .field("channel", &C::channel, {.doc = "channel of the mocap_frame_t messages"})
          .field(
              "name", &C::name,
              {.doc = "stream name for messages and the summary", .defaultText = "lcm:<channel>"})
          .field("frame_rate", &C::frameRate,
                 {.doc = "nominal frame rate, 0 when unknown", .unit = "Hz", .min = 0.0})
          .field("window", &C::window,
                 {.doc = "frames that may wait behind a missing one before it is given up",
                  .min = 0.0})
          .field("gap_timeout", &C::gapTimeout,
                 {.doc = "how long a missing frame is waited for", .unit = "s", .min = 0.0})
          .field("buffer", &C::buffer,
                 {.doc = "frames buffered while the consumer pauses", .min = 1.0})
          .field("max_jump", &C::maxJump,
                 {.doc = "largest plausible jump of the frame index from the newest frame; a "
                         "frame beyond it is counted implausible and dropped",
                  .min = 1.0})
          .field("max_time_jump", &C::maxTimeJump,
                 {.doc = "largest plausible jump of the source time from the newest frame",
                  .unit = "s",
                  .min = 0.0,
                  .max = 86400.0}));
  return b;
}

}  // namespace

std::shared_ptr<const Schema> lcmMocapSourceSchema() {
  return lcmSourceBinding().schema();
}

std::unique_ptr<MocapSource> makeLcmMocapSource(const ConfigNode& c) {
  const LcmSourceConfig cfg = lcmSourceBinding().load(c);
  LcmMocapOptions o;
  o.url = cfg.url;
  o.channel = cfg.channel;
  if (o.channel.empty()) c["channel"].fail("expected a channel name");
  o.name = cfg.name;
  o.frameRate = cfg.frameRate;
  o.buffer.window = cfg.window;
  o.buffer.gapTimeout = cfg.gapTimeout;
  o.buffer.capacity = static_cast<std::size_t>(cfg.buffer);
  o.buffer.maxIndexJump = cfg.maxJump;
  o.buffer.maxTimeJump = cfg.maxTimeJump;
  try {
    return std::make_unique<LcmMocapSource>(std::move(o));
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    c["url"].fail(e.what());
  }
}

}  // namespace mrqp
