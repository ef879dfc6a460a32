# Contact-event detector plugins (mrqp/mocap/event_detector.hpp): `kinematic` proposes the
# events of a demonstration from the motion and its scene (mrqp detect-events).
mrqp_add_plugin(event_detector SOURCES kinematic_detector.cpp)
