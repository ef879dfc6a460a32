#include "mrqp/lcm/lcm_common.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>

#include "mrqp/error.hpp"

namespace mrqp {

TelemetryChannels::TelemetryChannels(std::string p)
    : prefix(std::move(p)),
      runInfo(prefix + "RUN_INFO"),
      command(prefix + "COMMAND"),
      contacts(prefix + "CONTACTS"),
      com(prefix + "COM"),
      tasks(prefix + "TASKS"),
      fsm(prefix + "FSM"),
      solver(prefix + "SOLVER"),
      contactEvent(prefix + "CONTACT_EVENT"),
      transition(prefix + "TRANSITION"),
      estimate(prefix + "ESTIMATE") {}

std::string TelemetryChannels::state(std::string_view entity) const {
  return fmt::format("{}STATE_{}", prefix, entity);
}

std::int64_t wallMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string effectiveLcmUrl(const std::string& url) {
  if (!url.empty()) return url;
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env && *env) return env;
  return "udpm://239.255.76.67:7667?ttl=0";
}

std::unique_ptr<lcm::LCM> openLcm(const std::string& url, std::string_view what) {
  const std::string effective = effectiveLcmUrl(url);
  auto connection = std::make_unique<lcm::LCM>(effective);
  if (connection->good()) return connection;
  const std::string shown =
      url.empty() ? fmt::format("{} (the default URL)", effective) : effective;
  if (effective.rfind("udpm://", 0) == 0)
    throw Error(fmt::format(
        "{}: LCM could not open {}. UDP multicast needs a multicast route (LCM says \"LCM "
        "requires a valid multicast route\"): add one on loopback with `sudo ip route add "
        "224.0.0.0/4 dev lo`, or use url memq:// (one process) or the lcm-log sink (a file), "
        "which need none",
        what, shown));
  if (effective.rfind("file://", 0) == 0)
    throw Error(fmt::format("{}: LCM could not open the log {} (missing folder or no permission?)",
                            what, shown));
  throw Error(
      fmt::format("{}: LCM could not open {}: expected udpm://GROUP:PORT?ttl=N, memq:// "
                  "or file:///PATH?mode=r|w",
                  what, shown));
}

}  // namespace mrqp
