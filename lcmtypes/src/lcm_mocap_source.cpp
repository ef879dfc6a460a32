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

std::vector<ParamInfo> lcmMocapSourceParams() {
  return {
      ParamInfo{"url", "string", "",
                "LCM URL; default: LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0 (add "
                "&recv_buf_size=4194304 for fast players)"},
      ParamInfo{"channel", "string", kDefaultMocapChannel, "channel of the mocap_frame_t messages"},
      ParamInfo{"name", "string", "lcm:<channel>", "stream name for messages and the summary"},
      ParamInfo{"frame_rate", "number", "0", "nominal frame rate (Hz), 0 when unknown"},
      ParamInfo{"window", "number", "8",
                "frames that may wait behind a missing one before it is given up"},
      ParamInfo{"gap_timeout", "number", "0.1", "seconds a missing frame is waited for (s)"},
      ParamInfo{"buffer", "number", "20000", "frames buffered while the consumer pauses"},
  };
}

std::unique_ptr<MocapSource> makeLcmMocapSource(const ConfigNode& c) {
  LcmMocapOptions o;
  o.url = c.get<std::string>("url", "");
  o.channel = c.get<std::string>("channel", kDefaultMocapChannel);
  if (o.channel.empty()) c["channel"].fail("expected a channel name");
  o.name = c.get<std::string>("name", "");
  o.frameRate = c.getNonNegative("frame_rate", 0.0);
  const double window = c.getNonNegative("window", 8.0);
  if (window != std::floor(window))
    c["window"].fail(fmt::format("expected a whole number of frames, got {}", window));
  o.buffer.window = static_cast<int>(window);
  o.buffer.gapTimeout = c.getNonNegative("gap_timeout", 0.1);
  const double capacity = c.getPositive("buffer", 20000.0);
  if (capacity != std::floor(capacity))
    c["buffer"].fail(fmt::format("expected a whole number of frames, got {}", capacity));
  o.buffer.capacity = static_cast<std::size_t>(capacity);
  try {
    return std::make_unique<LcmMocapSource>(std::move(o));
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    c["url"].fail(e.what());
  }
}

}  // namespace mrqp
