# Mocap source plugins. The parsers live in libmrqp_core (mrqp/mocap/bvh.hpp, mvnx.hpp,
# demonstrations.hpp) so that tests and tools use them directly; these modules only
# register the source types.
mrqp_add_plugin(mocap_bvh SOURCES bvh_source.cpp)
mrqp_add_plugin(mocap_mvnx SOURCES mvnx_source.cpp)
mrqp_add_plugin(mocap_synthetic SOURCES synthetic_source.cpp)
