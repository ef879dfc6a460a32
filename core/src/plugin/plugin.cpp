#include "mrqp/plugin/plugin.hpp"

#include <fmt/format.h>

#include "mrqp/error.hpp"

namespace mrqp {

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::Solver:
      return "solver";
    case PluginKind::Task:
      return "task";
    case PluginKind::Constraint:
      return "constraint";
    case PluginKind::MocapSource:
      return "mocap source";
    case PluginKind::TelemetrySink:
      return "telemetry sink";
    case PluginKind::EventDetector:
      return "event detector";
  }
  return "plugin";
}

void PluginRegistrar::addEventDetector(TypeInfo info, EventDetectorFactory /*factory*/) {
  throw PluginError(fmt::format(
      "event detector type '{}': this registrar does not accept event detectors", info.name));
}

}  // namespace mrqp
