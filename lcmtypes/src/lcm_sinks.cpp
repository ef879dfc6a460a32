#include "mrqp/lcm/lcm_sinks.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <lcm/lcm-cpp.hpp>

#include "mrqp/error.hpp"

namespace mrqp {

class LcmLiveSink::Writer final : public LcmWriter {
 public:
  Writer(lcm::LCM& lcm, std::atomic<long>& failures) : lcm_(lcm), failures_(failures) {}
  void write(const std::string& channel, const std::uint8_t* data, int size,
             std::int64_t) override {
    if (lcm_.publish(channel, data, static_cast<unsigned>(size)) != 0) ++failures_;
  }

 private:
  lcm::LCM& lcm_;
  std::atomic<long>& failures_;
};

LcmLiveSink::LcmLiveSink(const std::string& url, std::string prefix, double infoPeriod,
                         bool background)
    : url_(effectiveLcmUrl(url)),
      lcm_(openLcm(url, "telemetry sink 'lcm'")),
      direct_(std::make_unique<Writer>(*lcm_, failures_)),
      encoder_(std::move(prefix), infoPeriod) {
  if (background)
    background_ = std::make_unique<AsyncLcmWriter>(
        [w = direct_.get()](const std::string& channel, const std::uint8_t* data, int size,
                            std::int64_t utime) { w->write(channel, data, size, utime); });
}

LcmLiveSink::~LcmLiveSink() {
  background_.reset();
}

void LcmLiveSink::begin(const TelemetryInfo& info) {
  encoder_.begin(info, wallMicros(),
                 background_ ? static_cast<LcmWriter&>(*background_) : *direct_);
}

void LcmLiveSink::publish(const TelemetryFrame& frame) {
  encoder_.publish(frame, wallMicros(),
                   background_ ? static_cast<LcmWriter&>(*background_) : *direct_);
}

void LcmLiveSink::flush() {
  if (background_) background_->flush();
}

void LcmLiveSink::end() {
  flush();
}

long LcmLiveSink::dropped() const {
  return background_ ? background_->dropped() : 0;
}

std::string LcmLiveSink::describe() const {
  std::string s = fmt::format("lcm {} prefix {} ({} messages", url_, encoder_.channels().prefix,
                              encoder_.total());
  if (failures_ > 0) s += fmt::format(", {} failed to send", failures_.load());
  if (dropped() > 0)
    s += fmt::format(", {} dropped: the network was slower than the controller", dropped());
  return s + ")";
}

class LcmLogSink::Writer final : public LcmWriter {
 public:
  explicit Writer(const std::filesystem::path& file) : log_(file.string(), "w") {
    if (!log_.good())
      throw Error(fmt::format("telemetry sink 'lcm-log': cannot write {}: {}", file.string(),
                              std::strerror(errno)));
  }
  void write(const std::string& channel, const std::uint8_t* data, int size,
             std::int64_t utime) override {
    lcm::LogEvent event;
    event.eventnum = 0;  // the log numbers events itself
    event.timestamp = utime;
    event.channel = channel;
    event.datalen = size;
    event.data = const_cast<std::uint8_t*>(data);
    if (log_.writeEvent(&event) != 0) ++failures;
  }
  std::atomic<long> failures{0};

 private:
  lcm::LogFile log_;
};

LcmLogSink::LcmLogSink(std::filesystem::path file, std::string prefix, double infoPeriod,
                       bool background)
    : file_(std::move(file)), encoder_(std::move(prefix), infoPeriod) {
  const std::filesystem::path dir = file_.parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
      throw Error(fmt::format("telemetry sink 'lcm-log': cannot create the folder {} for {}: {}",
                              dir.string(), file_.filename().string(), ec.message()));
  }
  direct_ = std::make_unique<Writer>(file_);
  if (background)
    background_ = std::make_unique<AsyncLcmWriter>(
        [w = direct_.get()](const std::string& channel, const std::uint8_t* data, int size,
                            std::int64_t utime) { w->write(channel, data, size, utime); });
}

LcmLogSink::~LcmLogSink() {
  background_.reset();
}

void LcmLogSink::begin(const TelemetryInfo& info) {
  start_ = wallMicros();
  encoder_.begin(info, start_, background_ ? static_cast<LcmWriter&>(*background_) : *direct_);
}

void LcmLogSink::publish(const TelemetryFrame& frame) {
  if (closed_) return;
  encoder_.publish(frame, start_ + std::llround(frame.time * 1e6),
                   background_ ? static_cast<LcmWriter&>(*background_) : *direct_);
}

void LcmLogSink::end() {
  if (closed_) return;
  closed_ = true;
  const long dropped = background_ ? background_->dropped() : 0;
  background_.reset();  // writes what is queued
  const long failures = direct_->failures + dropped;
  direct_.reset();  // closes the file
  if (failures > 0)
    throw Error(
        fmt::format("telemetry sink 'lcm-log': {} of {} messages could not be written to {}",
                    failures, encoder_.total(), file_.string()));
}

std::string LcmLogSink::describe() const {
  return fmt::format("lcm-log {} prefix {} ({} messages)", file_.string(),
                     encoder_.channels().prefix, encoder_.total());
}

namespace {

struct LcmLiveSinkConfig {
  std::string url;
  std::string prefix = kDefaultTelemetryPrefix;
  double infoPeriod = 1.0;
  bool background = true;
};

struct LcmLogSinkConfig {
  std::string file = "run.lcmlog";
  std::string prefix = kDefaultTelemetryPrefix;
  double infoPeriod = 1.0;
  bool background = true;
};

// prefix, info_period and background, shared by both sinks.
template <class C>
Binding<C>& commonSinkFields(Binding<C>& b, const char* periodDoc, const char* backgroundDoc) {
  return b.field("prefix", &C::prefix, {.doc = "prefix of every channel name"})
      .field("info_period", &C::infoPeriod,
             {.doc = periodDoc, .unit = "s", .min = 0.0, .exclusiveMin = true})
      .field("background", &C::background, {.doc = backgroundDoc});
}

}  // namespace

const Binding<LcmLiveSinkConfig>& lcmLiveSinkBinding() {
  static const Binding<LcmLiveSinkConfig> b = [] {
    Binding<LcmLiveSinkConfig> s("lcm",
                                 "Every tick on LCM channels <prefix>STATE_<entity>, COMMAND, "
                                 "CONTACTS, COM, TASKS, FSM, TRANSITION, SOLVER (docs/lcm.md)");
    s.field("url", &LcmLiveSinkConfig::url,
            {.doc = "LCM URL (udpm://GROUP:PORT?ttl=0, memq://)",
             .defaultText = "LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0"});
    return commonSinkFields(s, "period of the run_info message",
                            "send from a background thread (the tick only encodes; messages "
                            "leave up to 2 ms later)");
  }();
  return b;
}

const Binding<LcmLogSinkConfig>& lcmLogSinkBinding() {
  static const Binding<LcmLogSinkConfig> b = [] {
    Binding<LcmLogSinkConfig> s(
        "lcm-log", "Every tick into an .lcmlog file (lcm-logplayer, lcm-spy, mrqp inspect)");
    s.field("file", &LcmLogSinkConfig::file,
            {.doc = "log file, relative to the run's output folder", .format = "path"});
    return commonSinkFields(s, "period of the run_info message (controller time)",
                            "write from a background thread (the tick only encodes)");
  }();
  return b;
}

std::shared_ptr<const Schema> lcmLiveSinkSchema() {
  return lcmLiveSinkBinding().schema();
}

std::shared_ptr<const Schema> lcmLogSinkSchema() {
  return lcmLogSinkBinding().schema();
}

std::unique_ptr<TelemetrySink> makeLcmLiveSink(const ConfigNode& c, const TelemetryContext&) {
  const LcmLiveSinkConfig o = lcmLiveSinkBinding().load(c);
  try {
    return std::make_unique<LcmLiveSink>(o.url, o.prefix, o.infoPeriod, o.background);
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    c["url"].fail(e.what());
  }
}

std::unique_ptr<TelemetrySink> makeLcmLogSink(const ConfigNode& c,
                                              const TelemetryContext& context) {
  const LcmLogSinkConfig o = lcmLogSinkBinding().load(c);
  if (o.file.empty()) c["file"].fail("expected a file name");
  std::filesystem::path file(o.file);
  if (file.is_relative()) file = context.outputDirectory / file;
  try {
    return std::make_unique<LcmLogSink>(file, o.prefix, o.infoPeriod, o.background);
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    c["file"].fail(e.what());
  }
}

}  // namespace mrqp
