# Constraint plugins: one source file and one line each.
mrqp_add_plugin(constraint_dynamics SOURCES dynamics.cpp)
mrqp_add_plugin(constraint_torque_limits SOURCES torque_limits.cpp)
mrqp_add_plugin(constraint_contact SOURCES contact.cpp)
mrqp_add_plugin(constraint_friction_cone SOURCES friction_cone.cpp)
mrqp_add_plugin(constraint_joint_limits SOURCES joint_limits.cpp)
mrqp_add_plugin(constraint_collision SOURCES collision.cpp)
mrqp_add_plugin(constraint_balance SOURCES balance.cpp)
