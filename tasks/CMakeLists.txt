# Task plugins: one source file and one line each.
mrqp_add_plugin(task_posture SOURCES posture.cpp)
mrqp_add_plugin(task_com SOURCES com.cpp)
mrqp_add_plugin(task_transform SOURCES transform.cpp)
mrqp_add_plugin(task_surface_orientation SOURCES surface_orientation.cpp)
mrqp_add_plugin(task_surface_transform SOURCES surface_transform.cpp)
mrqp_add_plugin(task_torque_rate SOURCES torque_rate.cpp)
