/// @file
/// Registers the "lcm" mocap source: mocap_frame_t messages on an LCM channel, buffered and
/// delivered in frame order.

#include "mrqp/lcm/lcm_mocap_source.hpp"
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("mocap_lcm") {
  const auto schema = mrqp::lcmMocapSourceSchema();
  registrar.addMocapSource({"lcm", schema->doc(), schema}, &mrqp::makeLcmMocapSource);
}
