# Telemetry sink plugins: `lcm` (live) and `lcm-log` (.lcmlog file). The code lives in the
# mrqp_lcm library (lcmtypes/) that the mrqp command and the tests share; this module only
# registers the types.
mrqp_add_plugin(telemetry_lcm SOURCES lcm_sinks.cpp LIBRARIES mrqp_lcm)
