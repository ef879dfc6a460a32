# Mocap source plugins. The parsers live in libmrqp_core (mrqp/mocap/bvh.hpp, mvnx.hpp) so
# that tests and tools use them directly; these modules only register the source types. The
# synthetic source streams the built-in demonstrations of mrqp_demo_gen (apps/mrqp-demo-gen),
# a static library this module carries.
mrqp_add_plugin(mocap_bvh SOURCES bvh_source.cpp)
mrqp_add_plugin(mocap_mvnx SOURCES mvnx_source.cpp)
mrqp_add_plugin(mocap_synthetic SOURCES synthetic_source.cpp LIBRARIES mrqp_demo_gen)
