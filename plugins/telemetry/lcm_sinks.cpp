/// @file
/// Registers the telemetry sinks "lcm" (live on an LCM URL) and "lcm-log" (a log file).

#include "mrqp/lcm/lcm_sinks.hpp"
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("telemetry_lcm") {
  registrar.addTelemetrySink({"lcm",
                              "Every tick on LCM channels <prefix>STATE_<entity>, COMMAND, "
                              "CONTACTS, COM, TASKS, FSM, SOLVER (docs/lcm.md)",
                              mrqp::lcmLiveSinkSchema()},
                             &mrqp::makeLcmLiveSink);
  registrar.addTelemetrySink(
      {"lcm-log", "Every tick into an .lcmlog file (lcm-logplayer, lcm-spy, mrqp inspect)",
       mrqp::lcmLogSinkSchema()},
      &mrqp::makeLcmLogSink);
}
