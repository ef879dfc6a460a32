# The `lcm` mocap source plugin: frames from `mrqp mocap-play` or a live system over LCM.
# The source lives in the mrqp_lcm library (lcmtypes/); this module only registers it.
mrqp_add_plugin(mocap_lcm SOURCES lcm_source.cpp LIBRARIES mrqp_lcm)
