# Estimator plugins (`estimators: [{type: ...}]`, mrqp/control/estimator.hpp): what refines the
# controller's belief about an object while it is held. One source file and one line each.
mrqp_add_plugin(estimators SOURCES object_inertia.cpp)
