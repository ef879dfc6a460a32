# LCM telemetry benchmarks (included by bench/CMakeLists.txt with ${src} set): capture and
# publish per tick, against the tick of the standing humanoid.
if(TARGET mrqp_lcm)
  mrqp_add_bench(bench_lcm ${src} LIBS mrqp_lcm mrqp_test_support)
  add_dependencies(bench_lcm mrqp_plugin_dense_active_set mrqp_plugin_task_com mrqp_plugin_task_posture
                   mrqp_plugin_constraint_dynamics mrqp_plugin_constraint_torque_limits
                   mrqp_plugin_constraint_contact mrqp_plugin_constraint_friction_cone
                   mrqp_plugin_constraint_joint_limits)
endif()
