#include "mrqp/plugin/plugin.hpp"

namespace mrqp {

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::Solver: return "solver";
    case PluginKind::Task: return "task";
    case PluginKind::Constraint: return "constraint";
    case PluginKind::MocapSource: return "mocap source";
    case PluginKind::TelemetrySink: return "telemetry sink";
    case PluginKind::EventDetector: return "event detector";
  }
  return "plugin";
}

}  // namespace mrqp
