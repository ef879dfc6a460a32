/// @file
/// Registers the "lcm" mocap source: mocap_frame_t messages on an LCM channel, buffered and
/// delivered in frame order.

#include "mrqp/lcm/lcm_mocap_source.hpp"
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("mocap_lcm") {
  registrar.addMocapSource(
      {"lcm", "Live mocap frames over LCM (mrqp mocap-play, or a live system), in frame order",
       mrqp::lcmMocapSourceParams()},
      &mrqp::makeLcmMocapSource);
}
