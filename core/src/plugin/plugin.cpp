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
    case PluginKind::ObjectKind:
      return "object kind";
    case PluginKind::Estimator:
      return "estimator";
  }
  return "plugin";
}

const char* discriminatorOf(PluginKind kind) {
  return kind == PluginKind::ObjectKind ? "kind" : "type";
}

}  // namespace mrqp
